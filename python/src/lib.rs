//! `gundamq._native`: the Python binding. It converts arguments and
//! results between Python and the gundamq crate and releases the GIL while
//! Rust works; the environments, planners and runs are the crate's
//! ([`gundamq::gym`], [`gundamq::experiment`]). The Python package
//! (`gundamq/`) builds the Gymnasium classes on top.

use gundamq::env::{Mode, StepInfo};
use gundamq::experiment::compare::{run_compare, CompareConfig, Method, MAX_JOBS_PER_CORE};
use gundamq::experiment::outputs::results_json;
use gundamq::experiment::query::{run_query, QueryMap};
use gundamq::experiment::suite::ScenarioSpec;
use gundamq::grid::{Cell, Connectivity, OccupancyGrid};
use gundamq::gym::fields::{velocity_bound, FieldSizes, FieldsMut};
use gundamq::gym::frame::{render_ansi, render_rgb};
use gundamq::gym::vector::{Command, VectorEnv};
use gundamq::gym::{Action, ActionKind, GymConfig, GymEnv, GymInfo, ObservationKind};
use gundamq::plan::Algorithm;
use pyo3::exceptions::{PyOSError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyByteArray, PyDict};

/// A library error as the Python exception a user expects.
fn py_err(e: gundamq::Error) -> PyErr {
    match e {
        gundamq::Error::Io { .. } => PyOSError::new_err(e.to_string()),
        _ => PyValueError::new_err(e.to_string()),
    }
}

fn parse_mode(mode: &str) -> PyResult<Mode> {
    mode.parse().map_err(py_err)
}

fn config(
    scenario: &str,
    mode: &str,
    robot: Option<String>,
    velocity_actions: bool,
    (max_episode_steps, phases, observation): (Option<usize>, Option<String>, &str),
) -> PyResult<GymConfig> {
    Ok(GymConfig {
        max_episode_steps,
        observation: observation.parse::<ObservationKind>().map_err(py_err)?,
        phases: phases.map(|p| p.parse()).transpose().map_err(py_err)?,
        scenario: scenario.to_string(),
        mode: parse_mode(mode)?,
        robot,
        actions: if velocity_actions {
            ActionKind::Velocity
        } else {
            ActionKind::Compass
        },
    })
}

/// The info keys, in the order the vector environment lists them.
const INFO_KEYS: [&str; 13] = [
    "reward_progress",
    "reward_collision",
    "reward_smoothness",
    "reward_terminal",
    "reached",
    "collision",
    "distance",
    "time",
    "steps",
    "x",
    "y",
    "theta",
    "seed",
];

/// One info value as a Python object.
fn info_value<'py>(py: Python<'py>, i: &GymInfo, key: usize) -> PyResult<Bound<'py, PyAny>> {
    let s: &StepInfo = &i.step;
    Ok(match key {
        0 => s.terms.progress.into_pyobject(py)?.into_any(),
        1 => s.terms.collision.into_pyobject(py)?.into_any(),
        2 => s.terms.smoothness.into_pyobject(py)?.into_any(),
        3 => s.terms.terminal.into_pyobject(py)?.into_any(),
        4 => s.reached.into_pyobject(py)?.to_owned().into_any(),
        5 => s.collision.into_pyobject(py)?.to_owned().into_any(),
        6 => s.distance.into_pyobject(py)?.into_any(),
        7 => s.time.into_pyobject(py)?.into_any(),
        8 => s.steps.into_pyobject(py)?.into_any(),
        9 => i.pose[0].into_pyobject(py)?.into_any(),
        10 => i.pose[1].into_pyobject(py)?.into_any(),
        11 => i.pose[2].into_pyobject(py)?.into_any(),
        _ => i.seed.into_pyobject(py)?.into_any(),
    })
}

fn info_dict<'py>(py: Python<'py>, i: &GymInfo) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (k, name) in INFO_KEYS.iter().enumerate() {
        d.set_item(name, info_value(py, i, k)?)?;
    }
    Ok(d)
}

/// One info value of every environment as a little-endian buffer:
/// float64, except `reached` and `collision` (bool, a byte each), `steps`
/// (int64) and `seed` (uint64), the dtypes `vector.py` reads them as.
/// Buffers instead of lists of Python objects: a vector step's infos are
/// 13 × N values.
fn info_buffer<'py>(py: Python<'py>, infos: &[GymInfo], key: usize) -> Bound<'py, PyByteArray> {
    let mut bytes: Vec<u8> = Vec::with_capacity(infos.len() * 8);
    for i in infos {
        let s: &StepInfo = &i.step;
        let float = match key {
            0 => s.terms.progress,
            1 => s.terms.collision,
            2 => s.terms.smoothness,
            3 => s.terms.terminal,
            6 => s.distance,
            7 => s.time,
            9..=11 => i.pose[key - 9],
            4 | 5 => {
                bytes.push(u8::from(if key == 4 { s.reached } else { s.collision }));
                continue;
            }
            8 => {
                bytes.extend((s.steps as i64).to_le_bytes());
                continue;
            }
            _ => {
                bytes.extend(i.seed.to_le_bytes());
                continue;
            }
        };
        bytes.extend(float.to_le_bytes());
    }
    PyByteArray::new(py, &bytes)
}

/// The fields' buffers in [`FieldsMut`]'s order (`window`, `coarse`,
/// `velocity`, `goal`, `scan`; the ones this observation lacks are empty).
type Arrays<'py> = [Bound<'py, PyByteArray>; 5];

/// Five fresh bytearrays of `lens` floats, filled by `fill` through f32
/// views of their buffers (without the GIL): each observation is written
/// once, straight into the memory NumPy then wraps. `fill` returns what it
/// computed; the buffers are new, so no Python code can see them meanwhile.
fn filled<'py, T: Send>(
    py: Python<'py>,
    lens: [usize; 5],
    fill: impl FnOnce(FieldsMut) -> gundamq::Result<T> + Send,
) -> PyResult<(Arrays<'py>, T)> {
    let new = |n: usize| PyByteArray::new_with(py, n * 4, |_| Ok(()));
    let arrays = [
        new(lens[0])?,
        new(lens[1])?,
        new(lens[2])?,
        new(lens[3])?,
        new(lens[4])?,
    ];
    // SAFETY: the five bytearrays were just made and are not shared or
    // resized while the views live (they end with this function's call of
    // `fill`); CPython allocates their buffers 16-byte aligned, which
    // `as_f32` checks.
    let [w, c, v, g, s] = &arrays;
    let views = unsafe {
        [
            w.as_bytes_mut(),
            c.as_bytes_mut(),
            v.as_bytes_mut(),
            g.as_bytes_mut(),
            s.as_bytes_mut(),
        ]
    };
    let result = match views.map(as_f32) {
        [Some(window), Some(coarse), Some(velocity), Some(goal), Some(scan)] => py.detach(|| {
            fill(FieldsMut {
                window,
                coarse,
                velocity,
                goal,
                scan,
            })
        }),
        _ => {
            return Err(pyo3::exceptions::PyRuntimeError::new_err(
                "bytearray buffer is not 4-byte aligned",
            ))
        }
    }
    .map_err(py_err)?;
    Ok((arrays, result))
}

/// A byte buffer as floats, when it is aligned for them.
fn as_f32(bytes: &mut [u8]) -> Option<&mut [f32]> {
    // SAFETY: every bit pattern is a valid f32.
    let (head, floats, tail) = unsafe { bytes.align_to_mut::<f32>() };
    (head.is_empty() && tail.is_empty()).then_some(floats)
}

/// One environment: reset and step return the observation's fields as
/// float32 bytes, then the reward, flags and info.
#[pyclass(module = "gundamq._native")]
struct NativeEnv {
    env: GymEnv,
    sizes: FieldSizes,
}

type StepResult<'py> = (Arrays<'py>, f64, bool, bool, Bound<'py, PyDict>);

impl NativeEnv {
    /// Runs `act` on the environment without the GIL and returns its
    /// observation, reward, flags and info.
    fn run<'py>(
        &mut self,
        py: Python<'py>,
        act: impl FnOnce(&mut GymEnv) -> gundamq::Result<GymInfo> + Send,
    ) -> PyResult<StepResult<'py>> {
        let env = &mut self.env;
        let (raw, info) = filled(py, self.sizes.lens(), |out| {
            let info = act(env)?;
            env.write_fields(out);
            Ok(info)
        })?;
        Ok((
            raw,
            info.step.reward,
            info.step.terminated,
            info.step.truncated,
            info_dict(py, &info)?,
        ))
    }
}

#[pymethods]
impl NativeEnv {
    #[new]
    #[pyo3(signature = (scenario, mode, robot=None, velocity_actions=false, max_episode_steps=None, phases=None, observation="grid"))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        scenario: &str,
        mode: &str,
        robot: Option<String>,
        velocity_actions: bool,
        max_episode_steps: Option<usize>,
        phases: Option<String>,
        observation: &str,
    ) -> PyResult<Self> {
        let cfg = config(
            scenario,
            mode,
            robot,
            velocity_actions,
            (max_episode_steps, phases, observation),
        )?;
        let env = py.detach(|| GymEnv::new(cfg)).map_err(py_err)?;
        let sizes = env.field_sizes();
        Ok(NativeEnv { env, sizes })
    }

    fn reset<'py>(&mut self, py: Python<'py>, seed: u64) -> PyResult<StepResult<'py>> {
        self.run(py, |env| env.reset(seed))
    }

    fn step<'py>(&mut self, py: Python<'py>, action: usize) -> PyResult<StepResult<'py>> {
        self.run(py, |env| env.step(Action::Compass(action)))
    }

    fn step_velocity<'py>(&mut self, py: Python<'py>, v: f64, omega: f64) -> PyResult<StepResult<'py>> {
        self.run(py, |env| env.step(Action::Velocity([v, omega])))
    }

    /// `(width, height, rgb bytes)` of the world now, about `width` px wide.
    fn render_rgb<'py>(&self, py: Python<'py>, width: u32) -> PyResult<(u32, u32, Bound<'py, PyByteArray>)> {
        let frame = render_rgb(&self.env, width).map_err(py_err)?;
        Ok((frame.width, frame.height, PyByteArray::new(py, &frame.rgb)))
    }

    fn render_ansi(&self) -> String {
        render_ansi(&self.env)
    }

    /// Sizes, bounds and the robot and scenario in one dict.
    fn describe<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        describe(py, &self.env)
    }
}

/// The scanner as `robot --json` reports it, as a dict.
fn lidar_dict<'py>(py: Python<'py>, l: &gundamq::robot::lidar::RobotLidar) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let c = l.config;
    d.set_item("frame", &l.frame)?;
    d.set_item("beams", c.beams)?;
    d.set_item("fov", c.fov)?;
    d.set_item("range_min", c.range_min)?;
    d.set_item("range_max", c.range_max)?;
    d.set_item("rate", c.rate)?;
    d.set_item("noise_std", c.noise_std)?;
    d.set_item("dropout", c.dropout)?;
    d.set_item("mount", (c.mount[0], c.mount[1], c.mount[2]))?;
    let (angle_min, inc) = c.angles();
    d.set_item("angle_min", angle_min)?;
    d.set_item("angle_increment", inc)?;
    let name = |s| serde_json::to_value(s).ok().and_then(|v| v.as_str().map(String::from));
    let sources = PyDict::new(py);
    sources.set_item("frame", name(l.sources.frame))?;
    sources.set_item("numbers", name(l.sources.numbers))?;
    d.set_item("sources", sources)?;
    Ok(d)
}

fn describe<'py>(py: Python<'py>, env: &GymEnv) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let bound = velocity_bound(env.robot());
    let kind = env.config.observation;
    d.set_item("observation", kind.name())?;
    let fields: Vec<&str> = ["window", "coarse", "velocity", "goal", "scan"]
        .into_iter()
        .zip(env.field_sizes().lens())
        .filter(|&(_, len)| len > 0)
        .map(|(name, _)| name)
        .collect();
    d.set_item("fields", fields)?;
    match env.lidar() {
        Some(l) => d.set_item("lidar", lidar_dict(py, l)?)?,
        None => d.set_item("lidar", py.None())?,
    }
    let obs = env.observation();
    let s = env.scenario();
    let lim = env.robot().limits;
    d.set_item("history", obs.history)?;
    d.set_item("window", obs.window)?;
    d.set_item("coarse", obs.coarse)?;
    d.set_item("velocity_bound", (bound[0], bound[1], bound[2]))?;
    d.set_item("max_linear_speed", lim.max_linear_speed)?;
    d.set_item("max_angular_speed", lim.max_angular_speed)?;
    d.set_item("max_linear_acceleration", lim.max_linear_acceleration)?;
    d.set_item("max_angular_acceleration", lim.max_angular_acceleration)?;
    d.set_item("footprint_radius", env.robot().footprint_radius)?;
    d.set_item("scenario", &s.name)?;
    d.set_item("size", (s.size[0], s.size[1]))?;
    d.set_item("resolution", s.resolution)?;
    d.set_item("time_limit", s.timing.time_limit)?;
    d.set_item("control_period", s.timing.control_period)?;
    d.set_item("mode", env.mode().name())?;
    Ok(d)
}

/// N environments stepped on worker threads; see `gundamq.vector`.
#[pyclass(module = "gundamq._native")]
struct NativeVectorEnv {
    venv: VectorEnv,
}

type VectorResult<'py> = (Arrays<'py>, Vec<f64>, Vec<bool>, Vec<bool>, Bound<'py, PyDict>);

impl NativeVectorEnv {
    fn run<'py>(&mut self, py: Python<'py>, commands: Vec<Command>) -> PyResult<VectorResult<'py>> {
        let n = self.venv.envs.len();
        let lens = self.venv.sizes().lens().map(|l| l * n);
        let venv = &mut self.venv;
        let (raw, infos) = filled(py, lens, |out| venv.run(&commands, out))?;
        let d = PyDict::new(py);
        for (k, name) in INFO_KEYS.iter().enumerate() {
            d.set_item(name, info_buffer(py, &infos, k))?;
        }
        Ok((
            raw,
            infos.iter().map(|i| i.step.reward).collect(),
            infos.iter().map(|i| i.step.terminated).collect(),
            infos.iter().map(|i| i.step.truncated).collect(),
            d,
        ))
    }
}

/// Each environment's command: a reset with its seed where one is given,
/// else a step with its action.
fn commands<T>(actions: Vec<T>, resets: Vec<Option<u64>>, action: impl Fn(T) -> Action) -> PyResult<Vec<Command>> {
    if actions.len() != resets.len() {
        return Err(PyValueError::new_err(format!(
            "{} actions for {} reset seeds",
            actions.len(),
            resets.len()
        )));
    }
    Ok(actions
        .into_iter()
        .zip(resets)
        .map(|(a, r)| match r {
            Some(seed) => Command::Reset(seed),
            None => Command::Step(action(a)),
        })
        .collect())
}

#[pymethods]
impl NativeVectorEnv {
    #[new]
    #[pyo3(signature = (num_envs, scenario, mode, robot=None, velocity_actions=false, max_episode_steps=None, phases=None, observation="grid"))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        num_envs: usize,
        scenario: &str,
        mode: &str,
        robot: Option<String>,
        velocity_actions: bool,
        max_episode_steps: Option<usize>,
        phases: Option<String>,
        observation: &str,
    ) -> PyResult<Self> {
        if !(1..=MAX_VECTOR_ENVS).contains(&num_envs) {
            return Err(PyValueError::new_err(format!(
                "num_envs must be in 1..={MAX_VECTOR_ENVS}, got {num_envs}"
            )));
        }
        let cfg = config(
            scenario,
            mode,
            robot,
            velocity_actions,
            (max_episode_steps, phases, observation),
        )?;
        let venv = py.detach(|| VectorEnv::new(&cfg, num_envs)).map_err(py_err)?;
        Ok(NativeVectorEnv { venv })
    }

    /// Resets every environment `i` with `seeds[i]`.
    fn reset<'py>(&mut self, py: Python<'py>, seeds: Vec<u64>) -> PyResult<VectorResult<'py>> {
        let cmds = seeds.into_iter().map(Command::Reset).collect();
        self.run(py, cmds)
    }

    /// Steps environment `i` with `actions[i]`, or resets it where `resets[i]` is a seed.
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        actions: Vec<usize>,
        resets: Vec<Option<u64>>,
    ) -> PyResult<VectorResult<'py>> {
        let cmds = commands(actions, resets, Action::Compass)?;
        self.run(py, cmds)
    }

    fn step_velocity<'py>(
        &mut self,
        py: Python<'py>,
        actions: Vec<[f64; 2]>,
        resets: Vec<Option<u64>>,
    ) -> PyResult<VectorResult<'py>> {
        let cmds = commands(actions, resets, Action::Velocity)?;
        self.run(py, cmds)
    }

    /// Whether the environments step on worker threads (else one after another).
    #[getter]
    fn get_parallel(&self) -> bool {
        self.venv.parallel
    }

    #[setter]
    fn set_parallel(&mut self, parallel: bool) {
        self.venv.parallel = parallel;
    }

    fn describe<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        describe(py, &self.venv.envs[0])
    }
}

/// `plan --json`'s object as a JSON string. `blocked` (width, height,
/// one byte per cell, row 0 at the bottom) replaces `map` when given.
#[pyfunction]
#[pyo3(signature = (map, blocked, start, goal, algo, connectivity, seed, density))]
#[allow(clippy::too_many_arguments)]
fn plan(
    py: Python<'_>,
    map: &str,
    blocked: Option<(usize, usize, Vec<u8>)>,
    start: Option<(usize, usize)>,
    goal: Option<(usize, usize)>,
    algo: &str,
    connectivity: u8,
    seed: u64,
    density: f64,
) -> PyResult<String> {
    let algo: Algorithm = algo.parse().map_err(py_err)?;
    let connectivity = match connectivity {
        4 => Connectivity::Four,
        8 => Connectivity::Eight,
        n => return Err(PyValueError::new_err(format!("connectivity must be 4 or 8, got {n}"))),
    };
    let cell = |c: Option<(usize, usize)>| c.map(|(x, y)| Cell::new(x, y));
    let (start, goal) = (cell(start), cell(goal));
    py.detach(|| {
        let query = match blocked {
            Some((w, h, _)) if w.checked_mul(h).is_none_or(|n| n > MAX_MAP_CELLS) => {
                return Err(gundamq::Error::invalid(
                    "map",
                    format!("a {w}×{h} array is more than the {MAX_MAP_CELLS} cells a map may have"),
                ))
            }
            Some((w, h, flags)) => QueryMap {
                name: format!("array {w}×{h}"),
                grid: OccupancyGrid::from_blocked(w, h, 1.0, flags.iter().map(|&b| b != 0).collect())?,
                start: None,
                goal: None,
            },
            None => QueryMap::resolve(map, density, seed, start, goal)?,
        };
        let report = run_query(&query, algo, connectivity, seed, start, goal)?;
        Ok(serde_json::to_string(&report).expect("reports serialize"))
    })
    .map_err(py_err)
}

/// `compare`'s `results.json` records as a JSON string.
#[pyfunction]
#[pyo3(signature = (scenarios, algos, modes, seeds, first_seed, follower, phases, perception, passive_safety, jobs))]
#[allow(clippy::too_many_arguments)]
fn compare(
    py: Python<'_>,
    scenarios: Vec<String>,
    algos: Option<Vec<String>>,
    modes: Vec<String>,
    seeds: u64,
    first_seed: u64,
    follower: &str,
    phases: &str,
    perception: &str,
    passive_safety: &str,
    jobs: Option<usize>,
) -> PyResult<String> {
    if seeds == 0 {
        return Err(PyValueError::new_err("seeds must be at least 1"));
    }
    let specs = scenarios
        .iter()
        .map(|s| ScenarioSpec::parse(s))
        .collect::<gundamq::Result<Vec<_>>>()
        .map_err(py_err)?;
    if specs.is_empty() {
        return Err(PyValueError::new_err("scenarios: give at least one"));
    }
    let algos: Vec<Method> = match algos {
        Some(a) => a
            .iter()
            .map(|s| s.parse())
            .collect::<gundamq::Result<_>>()
            .map_err(py_err)?,
        None => Method::all(),
    };
    let mut cfg = CompareConfig {
        algos,
        modes: modes.iter().map(|m| parse_mode(m)).collect::<PyResult<_>>()?,
        seeds,
        first_seed,
        phases: Some(phases.parse().map_err(py_err)?),
        ..Default::default()
    };
    cfg.nav.local = follower.parse().map_err(py_err)?;
    cfg.nav.perception = perception.parse().map_err(py_err)?;
    cfg.nav.dwa.passive_safety = passive_safety.parse().map_err(py_err)?;
    if cfg.algos.contains(&Method::GundamQ) {
        let policy = gundamq::agent::model::Policy::shipped().map_err(py_err)?;
        cfg.policy = Some(std::sync::Arc::new(policy));
    }
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    if let Some(j) = jobs.filter(|&j| j > MAX_JOBS_PER_CORE * cores) {
        return Err(PyValueError::new_err(format!(
            "jobs must be at most {} ({MAX_JOBS_PER_CORE} per core), got {j}",
            MAX_JOBS_PER_CORE * cores
        )));
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.unwrap_or(cores))
        .build()
        .map_err(|e| PyOSError::new_err(e.to_string()))?;
    let cancel = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    cfg.cancel = Some(cancel.clone());
    // The run works on its own thread while this one, holding the GIL
    // between short waits, lets Ctrl-C through: it stops the run between
    // episodes and raises KeyboardInterrupt.
    let (specs, cfg) = (&specs, &cfg);
    std::thread::scope(|scope| {
        let (tx, rx) = std::sync::mpsc::channel();
        scope.spawn(move || {
            let _ = tx.send(pool.install(|| run_compare(specs, cfg, &|| {})));
        });
        let mut rx = rx;
        loop {
            let wait = std::time::Duration::from_millis(50);
            // The receiver goes into the GIL-free wait and back (it is Send, not Sync).
            let (got, back) = py.detach(move || (rx.recv_timeout(wait), rx));
            rx = back;
            match got {
                Ok(records) => {
                    let records = records.map_err(py_err)?;
                    return Ok(serde_json::to_string(&results_json(&records)).expect("records serialize"));
                }
                Err(std::sync::mpsc::RecvTimeoutError::Timeout) => {
                    if let Err(interrupt) = py.check_signals() {
                        cancel.store(true, std::sync::atomic::Ordering::Relaxed);
                        let _ = py.detach(move || rx.recv());
                        return Err(interrupt);
                    }
                }
                Err(std::sync::mpsc::RecvTimeoutError::Disconnected) => {
                    return Err(PyOSError::new_err("the comparison run's thread ended without a result"))
                }
            }
        }
    })
}

/// The most environments one vector environment holds.
const MAX_VECTOR_ENVS: usize = 4096;
/// The most cells a map array handed to `plan` may have (as a scenario's grid).
const MAX_MAP_CELLS: usize = 16 << 20;

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<NativeEnv>()?;
    m.add_class::<NativeVectorEnv>()?;
    m.add_function(wrap_pyfunction!(plan, m)?)?;
    m.add_function(wrap_pyfunction!(compare, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("MAX_RENDER_WIDTH", gundamq::gym::frame::MAX_RENDER_WIDTH)?;
    m.add("MAX_RENDER_PIXELS", gundamq::gym::frame::MAX_RENDER_PIXELS)?;
    m.add("MAX_VECTOR_ENVS", MAX_VECTOR_ENVS)?;
    m.add("MAX_MAP_CELLS", MAX_MAP_CELLS)?;
    Ok(())
}
