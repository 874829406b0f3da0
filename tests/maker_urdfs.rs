//! Robot descriptions as robot makers publish them: commented-out xacro
//! and the `xmlns:xacro` declaration, wheels turned by `rpy="-1.57 0 0"`,
//! slightly different wheel radii, dozens of fixed sensor links, meshes
//! that are not here, `<gazebo>`, `<transmission>`, `<ros2_control>` and
//! PyBullet `<contact>` elements, a spinning lidar, four-wheel skid steer,
//! xacro robots expanded with the real xacrodoc, and controller files.
//! Every expected number is computed by hand from the file's geometry.

mod common;

use gundamq::robot::urdf::{parse_urdf, UrdfOptions};
use gundamq::robot::xacro::XacroOptions;
use gundamq::robot::{DiffDrive, Source};
use std::path::{Path, PathBuf};

const INERTIA: &str = r#"<inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/>"#;

/// A wheel link and its continuous joint, turned the makers' way.
fn wheel(name: &str, y: f64, radius: f64, rpy: &str) -> String {
    format!(
        r#"<joint name="{name}_joint" type="continuous"><parent link="base_link"/><child link="{name}_link"/>
  <origin xyz="0.0 {y} 0.023" rpy="{rpy}"/><axis xyz="0 0 1"/></joint>
<link name="{name}_link">
  <visual><origin xyz="0 0 0" rpy="1.57 0 0"/><geometry><mesh filename="package://turtlebot3_description/meshes/wheels/left_tire.stl" scale="0.001 0.001 0.001"/></geometry></visual>
  <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><cylinder length="0.018" radius="{radius}"/></geometry></collision>
  <inertial><mass value="0.0285"/>{INERTIA}</inertial>
  <contact><lateral_friction value="1.0"/><rolling_friction value="0.0"/></contact>
</link>
<transmission name="{name}_tr"><type>transmission_interface/SimpleTransmission</type>
  <joint name="{name}_joint"><hardwareInterface>hardware_interface/VelocityJointInterface</hardwareInterface></joint></transmission>
<gazebo reference="{name}_link"><mu1>0.1</mu1><mu2>0.1</mu2></gazebo>
"#
    )
}

/// A TurtleBot3-Burger-like URDF as ROBOTIS shipped it: 0.14 m base box
/// 0.032 m behind the axle, wheels 0.033 m at y = ±0.08, a lidar on a
/// continuous joint with a wheel-sized cylinder, `sensors` fixed camera
/// links on the base, and the harmless xacro traces.
fn burger([left_radius, right_radius]: [f64; 2], sensors: usize) -> String {
    let mut s = String::from(
        r#"<?xml version="1.0" ?>
<!-- <xacro:include filename="$(find turtlebot3_description)/urdf/common_properties.xacro"/> -->
<robot name="turtlebot3_burger" xmlns:xacro="http://ros.org/wiki/xacro">
  <!-- <origin rpy="${-M_PI/2} 0 0"/> -->
  <link name="base_footprint"/>
  <joint name="base_joint" type="fixed"><parent link="base_footprint"/><child link="base_link"/><origin xyz="0 0 0.010" rpy="0 0 0"/></joint>
  <link name="base_link">
    <visual><origin xyz="-0.032 0 0.0" rpy="0 0 0"/><geometry><mesh filename="package://turtlebot3_description/meshes/bases/burger_base.stl" scale="0.001 0.001 0.001"/></geometry></visual>
    <collision><origin xyz="-0.032 0 0.070" rpy="0 0 0"/><geometry><box size="0.140 0.140 0.143"/></geometry></collision>
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.825"/>"#,
    );
    s += INERTIA;
    s += "</inertial>\n  </link>\n";
    s += &wheel("wheel_left", 0.08, left_radius, "-1.57 0 0");
    s += &wheel("wheel_right", -0.08, right_radius, "-1.57079632679 0 0");
    // The lidar spins about z on a continuous joint; its cylinder has the wheel's radius.
    s += &format!(
        r#"<joint name="scan_joint" type="continuous"><parent link="base_link"/><child link="base_scan"/><origin xyz="-0.032 0 0.172" rpy="0 0 0"/><axis xyz="0 0 1"/></joint>
<link name="base_scan"><collision><origin xyz="0.015 0 -0.0065" rpy="0 0 0"/><geometry><cylinder length="0.0315" radius="0.033"/></geometry></collision><inertial><mass value="0.114"/>{INERTIA}</inertial></link>
"#
    );
    for k in 0..sensors {
        s += &format!(
            r#"<joint name="camera_{k}_joint" type="fixed"><parent link="base_link"/><child link="camera_{k}_link"/><origin xyz="0.01 0 {}" rpy="0 0 0"/></joint>
<link name="camera_{k}_link"><visual><geometry><mesh filename="meshes/sensor.dae"/></geometry></visual><collision><geometry><box size="0.02 0.02 0.01"/></geometry></collision><inertial><mass value="0.001"/>{INERTIA}</inertial></link>
"#,
            0.1 + 0.002 * k as f64
        );
    }
    s += r#"<ros2_control name="GazeboSystem" type="system"><hardware><plugin>gazebo_ros2_control/GazeboSystem</plugin></hardware>
  <joint name="wheel_left_joint"><command_interface name="velocity"/><state_interface name="velocity"/></joint></ros2_control>
<gazebo><plugin name="turtlebot3_diff_drive" filename="libgazebo_ros_diff_drive.so"><wheel_separation>0.160</wheel_separation></plugin></gazebo>
</robot>
"#;
    s
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn a_maker_burger_loads_with_its_hand_computed_numbers() {
    let dir = tempfile::tempdir().unwrap();
    let r = DiffDrive::from_urdf(&write(dir.path(), "burger.urdf", &burger([0.033; 2], 32))).unwrap();
    assert_eq!(
        (r.left_wheels.as_slice(), r.right_wheels.as_slice()),
        (
            &["wheel_left_joint".to_string()][..],
            &["wheel_right_joint".to_string()][..]
        )
    );
    assert!((r.wheel_radius - 0.033).abs() < 1e-12);
    assert!(
        (r.wheel_separation - 0.160).abs() < 1e-12,
        "the lidar is not a wheel: {}",
        r.wheel_separation
    );
    // The base box's far corners, 0.102 m behind and 0.07 m beside the axle,
    // bound the footprint; sensors and the lidar sit inside it.
    assert!(
        (r.footprint_radius - 0.102f64.hypot(0.07)).abs() < 1e-9,
        "{}",
        r.footprint_radius
    );
    assert_eq!(
        (r.sources.wheel_radius, r.sources.max_linear_speed),
        (Source::Urdf, Source::Default)
    );
    assert!(r.notes.is_empty(), "{:?}", r.notes);
}

#[test]
fn slightly_different_wheel_radii_are_averaged_and_said() {
    let r = parse_urdf(
        &burger([0.0352, 0.0350], 0),
        Path::new("b.urdf"),
        &UrdfOptions::default(),
    )
    .unwrap();
    assert!((r.wheel_radius - 0.0351).abs() < 1e-12, "{}", r.wheel_radius);
    assert!(
        r.notes
            .iter()
            .any(|n| n.contains("wheel radii differ") && n.contains("0.0351")),
        "{:?}",
        r.notes
    );
    // More than 1 % apart is an error, not an average.
    let e = parse_urdf(&burger([0.036, 0.033], 0), Path::new("b.urdf"), &UrdfOptions::default()).unwrap_err();
    assert!(e.to_string().contains("differ by more than 1 %"), "{e}");
}

#[test]
fn a_mesh_only_base_falls_back_to_wheels_and_casters_and_says_so() {
    let text = burger([0.033; 2], 0)
        .replace(
            r#"<geometry><box size="0.140 0.140 0.143"/></geometry></collision>"#,
            r#"<geometry><mesh filename="package://x/base.stl"/></geometry></collision>"#,
        )
        .replace(
            r#"<joint name="scan_joint" type="continuous">"#,
            r#"<joint name="scan_joint" type="revolute">"#,
        );
    let r = parse_urdf(&text, Path::new("b.urdf"), &UrdfOptions::default()).unwrap();
    assert!(
        r.notes
            .iter()
            .any(|n| n.contains("no box, cylinder or sphere collision")),
        "{:?}",
        r.notes
    );
    // The hull of the wheels (0.033 m cylinders at y = ±0.08, width 0.018)
    // and the lidar (0.033 m at x = -0.017): at least the wheels' outer faces.
    assert!(r.footprint_radius >= 0.08 + 0.009, "{}", r.footprint_radius);
    let disc = UrdfOptions {
        footprint_radius: Some(0.105),
        ..Default::default()
    };
    let r = parse_urdf(&text, Path::new("b.urdf"), &disc).unwrap();
    assert!((r.footprint_radius - 0.105).abs() < 1e-12 && r.sources.footprint == Source::Scenario);
}

#[test]
fn a_four_wheel_skid_steer_with_lateral_axes_derives_one_separation() {
    let mut s = String::from(
        r#"<robot name="skid"><link name="base_link"><collision><geometry><box size="0.5 0.4 0.2"/></geometry></collision><inertial><mass value="20"/>"#,
    );
    s += INERTIA;
    s += "</inertial></link>\n";
    for (name, x, y) in [
        ("fl", 0.2, 0.25),
        ("rl", -0.2, 0.25),
        ("fr", 0.2, -0.25),
        ("rr", -0.2, -0.25),
    ] {
        s += &format!(
            r#"<joint name="{name}" type="continuous"><parent link="base_link"/><child link="{name}_l"/><origin xyz="{x} {y} 0"/><axis xyz="0 1 0"/></joint>
<link name="{name}_l"><collision><origin rpy="1.5707963 0 0"/><geometry><cylinder radius="0.1" length="0.05"/></geometry></collision><inertial><mass value="1"/>{INERTIA}</inertial></link>
"#
        );
    }
    s += "</robot>";
    let r = parse_urdf(&s, Path::new("skid.urdf"), &UrdfOptions::default()).unwrap();
    assert_eq!((r.left_wheels.len(), r.right_wheels.len()), (2, 2));
    assert!((r.wheel_separation - 0.5).abs() < 1e-12 && (r.wheel_radius - 0.1).abs() < 1e-12);
}

#[test]
fn unexpanded_xacro_in_text_is_refused_with_line_and_construct() {
    let good = burger([0.033; 2], 0);
    let cases = [
        (
            good.replace(r#"<joint name="base_joint""#, r#"<joint name="${namespace}base_joint""#),
            "`${namespace}` in joint/@name",
        ),
        (
            good.replace(
                "<link name=\"base_footprint\"/>",
                "<link name=\"base_footprint\"/>\n<xacro:include filename=\"x.xacro\"/>",
            ),
            "`<xacro:include>` in robot",
        ),
        (
            good.replace(r#"<mass value="0.825"/>"#, r#"<mass value="$(arg mass)"/>"#),
            "`$(arg mass)` in mass/@value",
        ),
    ];
    for (text, needle) in cases {
        let line = text
            .lines()
            .position(|l| {
                l.contains("${namespace}") || l.contains("<xacro:include filename=\"x") || l.contains("$(arg")
            })
            .unwrap()
            + 1;
        let e = parse_urdf(&text, Path::new("maker.urdf"), &UrdfOptions::default())
            .unwrap_err()
            .to_string();
        assert!(
            e.contains(&format!("maker.urdf:{line}: xacro:")) && e.contains(needle),
            "{e}"
        );
        assert!(e.contains("xacrodoc"), "says what to do: {e}");
    }
}

#[test]
fn a_controller_file_wins_and_sources_say_so() {
    let dir = tempfile::tempdir().unwrap();
    // The URDF's wheels are 0.288 m apart; the driver uses 0.287.
    let urdf = burger([0.033; 2], 0)
        .replace("0.0 0.08 0.023", "0.0 0.144 0.023")
        .replace("0.0 -0.08 0.023", "0.0 -0.144 0.023");
    let urdf = write(dir.path(), "waffle.urdf", &urdf);
    let yaml = write(
        dir.path(),
        "c.yaml",
        "diff_drive_controller:\n  ros__parameters:\n    wheel_separation: 0.287\n    wheel_radius: 0.033\n    linear.x.max_velocity: 0.26\n    angular.z.max_velocity: 1.82\n",
    );
    let options = UrdfOptions {
        controller: Some(yaml),
        limits: gundamq::robot::LimitOverrides {
            max_angular_speed: Some(1.0),
            ..Default::default()
        },
        ..Default::default()
    };
    let r = DiffDrive::from_urdf_with(&urdf, &options).unwrap();
    assert!((r.wheel_separation - 0.287).abs() < 1e-12);
    assert_eq!(r.sources.wheel_separation, Source::Controller);
    assert!(
        r.notes.iter().any(|n| n.contains("0.2870") && n.contains("0.2880")),
        "{:?}",
        r.notes
    );
    assert_eq!(
        (r.limits.max_linear_speed, r.sources.max_linear_speed),
        (0.26, Source::Controller)
    );
    // The scenario's [robot.limits] win over the controller file.
    assert_eq!(
        (r.limits.max_angular_speed, r.sources.max_angular_speed),
        (1.0, Source::Scenario)
    );
    assert_eq!(r.sources.max_linear_acceleration, Source::Default);
}

/// The maker-style Burger (r = 0.033, b = 0.160) on wheel speeds 2 and 4
/// rad/s drives a circle of radius (b/2)(ω_r+ω_l)/(ω_r−ω_l) = 0.24 m.
#[test]
fn the_maker_burger_drives_the_analytic_circle() {
    let dir = tempfile::tempdir().unwrap();
    let urdf = write(dir.path(), "burger.urdf", &burger([0.033; 2], 32));
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_gundamq"))
        .args([
            "run",
            "worlds/empty.toml",
            "--robot",
            urdf.to_str().unwrap(),
            "--controller",
            "wheels:2,4",
        ])
        .arg("--trace")
        .arg(dir.path().join("t.csv"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let trace = std::fs::read_to_string(dir.path().join("t.csv")).unwrap();
    let pts: Vec<[f64; 2]> = trace
        .lines()
        .skip(1)
        .map(|l| {
            let f: Vec<f64> = l.split(',').take(3).map(|v| v.parse().unwrap()).collect();
            [f[1], f[2]]
        })
        .skip(20) // past the acceleration from rest
        .take(200)
        .collect();
    let radius = common::fit_circle(&pts).1;
    assert!((radius - 0.24).abs() < 0.03 * 0.24, "radius {radius}");
}

/// xacrodoc is needed here; outside CI a missing one skips with a message.
fn xacrodoc_or_skip(test: &str) -> bool {
    if gundamq::robot::xacro::available() {
        return true;
    }
    assert!(
        std::env::var_os("CI").is_none(),
        "{test}: CI must have xacrodoc (.ci/run installs it)"
    );
    eprintln!("skipped {test}: xacrodoc is not installed (pip install xacrodoc)");
    false
}

/// The shipped xacro robot: a property, a macro used for both wheels, math
/// in `${}`, an `$(arg)` with a default and an include found with `$(find)`.
#[test]
fn a_xacro_robot_expands_through_xacrodoc() {
    if !xacrodoc_or_skip("a_xacro_robot_expands_through_xacrodoc") {
        return;
    }
    let robots = Path::new(env!("CARGO_MANIFEST_DIR")).join("robots");
    let file = robots.join("gundamq_bot_description/urdf/gundamq_bot.urdf.xacro");
    let options = UrdfOptions {
        xacro: XacroOptions {
            args: vec![("namespace".into(), "tb3_".into())],
            package_dirs: vec![robots.clone()],
        },
        ..Default::default()
    };
    let r = DiffDrive::from_urdf_with(&file, &options).unwrap();
    assert_eq!(r.left_wheels, ["tb3_wheel_left_joint"]);
    assert!((r.wheel_radius - 0.033).abs() < 1e-12 && (r.wheel_separation - 0.160).abs() < 1e-12);
    assert!(
        (r.footprint_radius - 0.102f64.hypot(0.07)).abs() < 1e-9,
        "{}",
        r.footprint_radius
    );
    // The wheel joints' velocity limit is max_speed / r: 0.22 m/s.
    assert!((r.limits.max_linear_speed - 0.22).abs() < 1e-9 && r.sources.max_linear_speed == Source::WheelJoints);
    assert!(
        r.notes[0].contains("xacrodoc") && r.notes[0].contains("namespace:=tb3_"),
        "{:?}",
        r.notes
    );
    // The default of the argument: no prefix.
    let plain = UrdfOptions {
        xacro: XacroOptions {
            args: vec![],
            package_dirs: vec![robots],
        },
        ..Default::default()
    };
    assert_eq!(
        DiffDrive::from_urdf_with(&file, &plain).unwrap().left_wheels,
        ["wheel_left_joint"]
    );
    // Nothing was written beside the robot.
    let beside: Vec<_> = std::fs::read_dir(file.parent().unwrap()).unwrap().collect();
    assert_eq!(beside.len(), 2, "{beside:?}");
}

/// A scenario names the xacro robot, its arguments, package directories
/// and controller file; the CLI prints the expanded robot as JSON.
#[test]
fn a_scenario_and_the_cli_load_the_xacro_robot_with_its_controller_file() {
    if !xacrodoc_or_skip("a_scenario_and_the_cli_load_the_xacro_robot_with_its_controller_file") {
        return;
    }
    let repo = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = tempfile::tempdir().unwrap();
    let text = format!(
        "[world]\nsize = [5.0, 5.0]\nresolution = 0.25\n[robot]\nurdf = \"{0}/robots/gundamq_bot_description/urdf/gundamq_bot.urdf.xacro\"\n\
         start = [1.0, 1.0, 0.0]\nxacro_args = {{ namespace = \"tb3_\" }}\npackage_dirs = [\"{0}/robots\"]\n\
         controller = \"{0}/robots/gundamq_bot_description/config/diff_drive_controller.yaml\"\n[goal]\nposition = [4.0, 4.0]\n",
        repo.display()
    );
    let world = write(dir.path(), "w.toml", &text);
    let s = gundamq::scenario::Scenario::load(&world).unwrap();
    let r = s.robot.load().unwrap();
    assert_eq!(r.left_wheels, ["tb3_wheel_left_joint"]);
    assert_eq!(
        (r.limits.max_linear_speed, r.sources.max_linear_speed),
        (0.22, Source::Controller)
    );
    assert_eq!(
        (r.limits.max_angular_acceleration, r.sources.max_angular_acceleration),
        (3.2, Source::Controller)
    );
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_gundamq"))
        .args([
            "robot",
            "robots/gundamq_bot_description/urdf/gundamq_bot.urdf.xacro",
            "--xacro-arg",
            "namespace:=tb3_",
        ])
        .args([
            "--package-dir",
            "robots",
            "--controller-params",
            "robots/gundamq_bot_description/config/diff_drive_controller.yaml",
            "--json",
        ])
        .current_dir(repo)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["max_linear_speed"], 0.22);
    assert_eq!(v["sources"]["max_linear_speed"], "controller");
    assert_eq!(v["sources"]["footprint"], "urdf");
    assert_eq!(v["left_wheels"][0], "tb3_wheel_left_joint");
    // Without xacrodoc the error says how to get it and which file needed it.
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_gundamq"))
        .args(["robot", "robots/gundamq_bot_description/urdf/gundamq_bot.urdf.xacro"])
        .current_dir(repo)
        .env("PATH", "/nonexistent")
        .env("HOME", "/nonexistent")
        .env_remove("GUNDAMQ_XACRODOC")
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && err.contains("pip install xacrodoc") && err.contains("gundamq_bot.urdf.xacro"),
        "{err}"
    );
}

/// TurtleBot3's Gazebo Classic LDS block as ROBOTIS ships it (in
/// `turtlebot3_burger.gazebo.xacro`, expanded).
const LDS_BLOCK: &str = r#"<gazebo reference="base_scan"><material>Gazebo/FlatBlack</material>
  <sensor type="ray" name="lds_lfcd_sensor"><pose>0 0 0 0 0 0</pose><visualize>false</visualize><update_rate>5</update_rate>
    <ray><scan><horizontal><samples>360</samples><resolution>1</resolution><min_angle>0.0</min_angle><max_angle>6.28319</max_angle></horizontal></scan>
      <range><min>0.120</min><max>3.5</max><resolution>0.015</resolution></range>
      <noise><type>gaussian</type><mean>0.0</mean><stddev>0.01</stddev></noise></ray>
    <plugin name="turtlebot3_laserscan" filename="libgazebo_ros_ray_sensor.so"><ros><remapping>~/out:=scan</remapping></ros><output_type>sensor_msgs/LaserScan</output_type><frame_name>base_scan</frame_name></plugin>
  </sensor></gazebo>
"#;

#[test]
fn the_lidar_frame_and_its_gazebo_numbers_come_from_the_description() {
    use gundamq::robot::lidar::LidarSource;
    let dir = tempfile::tempdir().unwrap();
    // The frame alone: base_scan, 0.032 m behind the axle, default numbers.
    let r = DiffDrive::from_urdf(&write(dir.path(), "b.urdf", &burger([0.033; 2], 0))).unwrap();
    let l = r.lidar.expect("base_scan names a lidar");
    assert_eq!(
        (l.frame.as_str(), l.sources.frame, l.sources.numbers),
        ("base_scan", LidarSource::Urdf, LidarSource::Default)
    );
    assert!(
        (l.config.mount[0] + 0.032).abs() < 1e-9 && l.config.mount[1].abs() < 1e-9,
        "{:?}",
        l.config.mount
    );
    assert_eq!((l.config.beams, l.config.range_max), (360, 3.5));
    // ROBOTIS's Gazebo block: its numbers, its full circle.
    let text = burger([0.033; 2], 0).replace("</robot>", &format!("{LDS_BLOCK}</robot>"));
    let l = DiffDrive::from_urdf(&write(dir.path(), "g.urdf", &text))
        .unwrap()
        .lidar
        .unwrap();
    assert_eq!(
        (l.sources.frame, l.sources.numbers),
        (LidarSource::Gazebo, LidarSource::Gazebo)
    );
    assert_eq!(
        (l.config.beams, l.config.fov, l.config.range_min),
        (360, std::f64::consts::TAU, 0.12)
    );
    assert_eq!((l.config.rate, l.config.noise_std), (5.0, 0.01));
    // A Gazebo Sim gpu_lidar on a link no name rule knows, a 160° field.
    let sim = r#"<joint name="front_joint" type="fixed"><parent link="base_link"/><child link="front_sensor"/><origin xyz="0.05 0 0.2" rpy="0 0 0.5"/></joint>
<link name="front_sensor"/>
<gazebo reference="front_sensor"><sensor name="front" type="gpu_lidar"><update_rate>10</update_rate>
  <lidar><scan><horizontal><samples>640</samples><min_angle>-1.396263</min_angle><max_angle>1.396263</max_angle></horizontal></scan>
  <range><min>0.08</min><max>10.0</max></range></lidar></sensor></gazebo>
</robot>"#;
    let text = burger([0.033; 2], 0)
        .replace("base_scan", "top_plate")
        .replace("</robot>", sim);
    let l = DiffDrive::from_urdf(&write(dir.path(), "s.urdf", &text))
        .unwrap()
        .lidar
        .unwrap();
    assert_eq!(l.frame, "front_sensor");
    assert_eq!((l.config.beams, l.config.rate, l.config.noise_std), (640, 10.0, 0.0));
    assert!((l.config.fov - 2.792526).abs() < 1e-9 && (l.config.mount[2] - 0.5).abs() < 1e-9);
    // A bad number names the element and its line.
    let bad = burger([0.033; 2], 0).replace(
        "</robot>",
        &format!("{}</robot>", LDS_BLOCK.replace("<samples>360", "<samples>many")),
    );
    let e = DiffDrive::from_urdf(&write(dir.path(), "x.urdf", &bad))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("x.urdf") && e.contains("samples") && e.contains("`many` is not a number"),
        "{e}"
    );
    // No lidar frame, no lidar; the CLI reports both.
    let plain = burger([0.033; 2], 0).replace("base_scan", "top_plate");
    assert!(DiffDrive::from_urdf(&write(dir.path(), "p.urdf", &plain))
        .unwrap()
        .lidar
        .is_none());
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_gundamq"))
        .args(["robot", dir.path().join("g.urdf").to_str().unwrap(), "--json"])
        .output()
        .unwrap();
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["lidar"]["frame"], "base_scan");
    assert_eq!(v["lidar"]["sources"]["numbers"], "gazebo");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_gundamq"))
        .args(["robot", dir.path().join("p.urdf").to_str().unwrap(), "--json"])
        .output()
        .unwrap();
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(v["lidar"].is_null());
}

#[test]
fn a_scenario_adds_overrides_or_removes_the_lidar() {
    use gundamq::robot::lidar::LidarSource;
    use gundamq::scenario::Scenario;
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "burger.urdf", &burger([0.033; 2], 0));
    write(
        dir.path(),
        "plain.urdf",
        &burger([0.033; 2], 0).replace("base_scan", "top_plate"),
    );
    let load = |urdf: &str, table: &str| {
        let text = format!(
            "[world]\nsize = [10.0, 10.0]\nresolution = 0.1\n[robot]\nurdf = \"{urdf}\"\nstart = [1.0, 1.0, 0.0]\n{table}[goal]\nposition = [8.0, 8.0]\n"
        );
        let file = write(dir.path(), "w.toml", &text);
        Scenario::load(&file).and_then(|s| s.robot.load())
    };
    // Off, although the description names base_scan.
    assert!(load("burger.urdf", "[robot.lidar]\nenabled = false\n")
        .unwrap()
        .lidar
        .is_none());
    // Added to a robot without one, on a link of its own, with numbers of its own.
    let l = load(
        "plain.urdf",
        "[robot.lidar]\nframe = \"top_plate\"\nbeams = 720\nrange_max = 12.0\n",
    )
    .unwrap()
    .lidar
    .unwrap();
    assert_eq!(
        (l.frame.as_str(), l.config.beams, l.config.range_max),
        ("top_plate", 720, 12.0)
    );
    assert_eq!(
        (l.sources.frame, l.sources.numbers),
        (LidarSource::Scenario, LidarSource::Scenario)
    );
    assert!(
        (l.config.mount[0] + 0.032).abs() < 1e-9,
        "top_plate sits where base_scan did"
    );
    // The description's frame, the scenario's noise.
    let l = load("burger.urdf", "[robot.lidar]\nnoise_std = 0.0\n")
        .unwrap()
        .lidar
        .unwrap();
    assert_eq!(
        (l.frame.as_str(), l.config.noise_std, l.sources.frame),
        ("base_scan", 0.0, LidarSource::Urdf)
    );
    // Bad numbers and frames name the field.
    let e = load("burger.urdf", "[robot.lidar]\nbeams = 0\n")
        .unwrap_err()
        .to_string();
    assert!(e.contains("w.toml") && e.contains("robot.lidar.beams"), "{e}");
    let e = load("burger.urdf", "[robot.lidar]\nfov = -1.0\n")
        .unwrap_err()
        .to_string();
    assert!(e.contains("robot.lidar.fov"), "{e}");
    let e = load("burger.urdf", "[robot.lidar]\nframe = \"nowhere\"\n")
        .unwrap_err()
        .to_string();
    assert!(e.contains("robot.lidar.frame") && e.contains("nowhere"), "{e}");
    let e = load("burger.urdf", "[robot.lidar]\nbeems = 10\n")
        .unwrap_err()
        .to_string();
    assert!(e.contains("beems"), "{e}");
}
