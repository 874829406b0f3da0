//! xacro: finding what is left unexpanded in a robot description, and
//! expanding a xacro file with the real tool.
//!
//! The check is XML-aware: only an element in the xacro namespace
//! (`xacro:include`, `xacro:property`, `xacro:macro`, `xacro:arg`, a macro
//! call, …) or a `${…}` / `$(…)` in an attribute value or in text is
//! unexpanded xacro. Comments, processing instructions and the
//! `xmlns:xacro` declaration that maker URDFs carry are not.
//!
//! Expansion runs **xacrodoc** (PyPI `xacrodoc`, "compile xacro files to
//! URDF without ROS"): it resolves `$(find pkg)` by searching the package
//! directories given for a `package.xml`, `$(arg …)` with defaults and
//! `NAME:=VALUE` arguments, and `$(optenv …)`, without a ROS install. The
//! PyPI `xacro` package cannot resolve `$(find …)` without ROS's
//! `ament_index_python`, which is why xacrodoc is the tool. The expanded
//! URDF is read from its standard output: nothing is written into the
//! user's tree.

use crate::{Error, Result};
use std::path::{Path, PathBuf};
use std::process::Command;

/// The namespace URIs xacro files declare (`xmlns:xacro="…"`).
const NAMESPACES: [&str; 4] = [
    "http://ros.org/wiki/xacro",
    "http://www.ros.org/wiki/xacro",
    "http://ros.org/wiki/xacro/",
    "http://www.ros.org/wiki/xacro/",
];

/// What to pass to xacro: `NAME:=VALUE` arguments and the directories
/// searched for packages (`$(find pkg)`, `package://pkg/…`).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct XacroOptions {
    pub args: Vec<(String, String)>,
    pub package_dirs: Vec<PathBuf>,
}

/// An unexpanded xacro construct: its 1-based line, what it is
/// (`${namespace}`, `<xacro:include>`) and where (`joint/@name`, `link`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Leftover {
    pub line: usize,
    pub construct: String,
    pub place: String,
}

/// The first `${…}` or `$(…)` in `s`, whole when it closes.
fn substitution(s: &str) -> Option<String> {
    let start = ["${", "$("].iter().filter_map(|m| s.find(m)).min()?;
    let close = if s[start + 1..].starts_with('{') { '}' } else { ')' };
    let rest = &s[start..];
    Some(match rest.find(close) {
        Some(end) if end < 80 => rest[..=end].to_string(),
        _ => rest.chars().take(40).collect::<String>() + "…",
    })
}

/// The first unexpanded xacro construct of a document, if any.
pub fn leftover(text: &str) -> std::result::Result<Option<Leftover>, roxmltree::Error> {
    let doc = match roxmltree::Document::parse(text) {
        Ok(doc) => doc,
        // `<xacro:…>` without the namespace declared.
        Err(roxmltree::Error::UnknownNamespace(prefix, pos)) if prefix == "xacro" => {
            return Ok(Some(Leftover {
                line: pos.row as usize,
                construct: "<xacro:…>".into(),
                place: "the document, whose xacro namespace is not even declared".into(),
            }))
        }
        Err(e) => return Err(e),
    };
    let line = |pos: usize| doc.text_pos_at(pos).row as usize;
    for node in doc.descendants() {
        if node.is_element() {
            let name = node.tag_name();
            if name.namespace().is_some_and(|ns| NAMESPACES.contains(&ns)) {
                let parent = node.parent_element().map_or("robot", |p| p.tag_name().name());
                return Ok(Some(Leftover {
                    line: line(node.range().start),
                    construct: format!("<xacro:{}>", name.name()),
                    place: parent.to_string(),
                }));
            }
            for a in node.attributes() {
                if let Some(s) = substitution(a.value()) {
                    return Ok(Some(Leftover {
                        line: line(a.range_value().start),
                        construct: s,
                        place: format!("{}/@{}", name.name(), a.name()),
                    }));
                }
            }
        } else if node.is_text() {
            if let Some(s) = node.text().and_then(substitution) {
                let parent = node.parent_element().map_or("robot", |p| p.tag_name().name());
                return Ok(Some(Leftover {
                    line: line(node.range().start),
                    construct: s,
                    place: format!("{parent}/text()"),
                }));
            }
        }
    }
    Ok(None)
}

/// Refuses text that still holds xacro, naming the line and the construct.
pub fn reject(text: &str, path: &Path) -> Result<()> {
    match leftover(text) {
        Ok(Some(l)) => Err(Error::format(
            path,
            l.line,
            "xacro",
            format!(
                "`{}` in {} is unexpanded xacro; load the file itself (gundamq expands xacro with xacrodoc: \
                 `pip install xacrodoc`) or expand it: `xacrodoc FILE -o robot.urdf`",
                l.construct, l.place
            ),
        )),
        Ok(None) => Ok(()),
        Err(e) => Err(xml_error(path, e)),
    }
}

/// Malformed XML, with its line.
pub fn xml_error(path: &Path, e: roxmltree::Error) -> Error {
    Error::format(path, e.pos().row as usize, "urdf", e.to_string())
}

/// Whether `path` names a xacro file (`….xacro`).
pub fn is_xacro_name(path: &Path) -> bool {
    path.extension().is_some_and(|e| e == "xacro")
}

/// The xacrodoc executable: `$GUNDAMQ_XACRODOC`, else `xacrodoc` on the
/// `PATH`, else pip's `--user` install (`~/.local/bin/xacrodoc`).
fn xacrodoc() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("GUNDAMQ_XACRODOC") {
        return Some(PathBuf::from(p));
    }
    let on_path = std::env::var_os("PATH").and_then(|paths| {
        std::env::split_paths(&paths)
            .map(|d| d.join("xacrodoc"))
            .find(|p| p.is_file())
    });
    on_path.or_else(|| {
        let user = PathBuf::from(std::env::var_os("HOME")?).join(".local/bin/xacrodoc");
        user.is_file().then_some(user)
    })
}

/// Whether xacrodoc can be run here.
pub fn available() -> bool {
    xacrodoc().is_some()
}

/// The URDF text of the xacro file `path`, expanded by xacrodoc with
/// `options`; the error names the file and says what to do.
pub fn expand(path: &Path, options: &XacroOptions) -> Result<String> {
    let fail = |reason: String| Error::format(path, 0, "xacro", reason);
    let Some(tool) = xacrodoc() else {
        return Err(fail(
            "this robot is xacro and expanding it needs xacrodoc, which is not installed: `pip install xacrodoc` \
             (or point GUNDAMQ_XACRODOC at it), or expand it yourself into a plain .urdf"
                .into(),
        ));
    };
    if !path.is_file() {
        return Err(Error::io(path, std::io::Error::from(std::io::ErrorKind::NotFound)));
    }
    let mut cmd = Command::new(&tool);
    cmd.arg(path);
    for dir in &options.package_dirs {
        cmd.arg("-d").arg(dir);
    }
    for (name, value) in &options.args {
        cmd.arg(format!("{name}:={value}"));
    }
    let out = cmd
        .output()
        .map_err(|e| fail(format!("cannot run {}: {e}", tool.display())))?;
    if !out.status.success() {
        let stderr = String::from_utf8_lossy(&out.stderr);
        let last = stderr
            .lines()
            .rev()
            .find(|l| !l.trim().is_empty())
            .unwrap_or("no message");
        return Err(fail(format!(
            "xacrodoc failed ({}): {last}; a missing package needs its parent directory as a package dir \
             (--package-dir DIR, or [robot] package_dirs)",
            out.status
        )));
    }
    String::from_utf8(out.stdout).map_err(|_| fail("xacrodoc wrote output that is not UTF-8".into()))
}

/// `NAME:=VALUE` as a pair.
pub fn parse_arg(s: &str) -> Result<(String, String)> {
    match s.split_once(":=") {
        Some((n, v)) if !n.trim().is_empty() => Ok((n.trim().to_string(), v.to_string())),
        _ => Err(Error::invalid(
            "xacro argument",
            format!("expected NAME:=VALUE, got `{s}`"),
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const NS: &str = r#"xmlns:xacro="http://ros.org/wiki/xacro""#;

    #[test]
    fn harmless_xacro_traces_are_not_leftovers() {
        let text = format!(
            "<?xml version=\"1.0\"?>\n<!-- <xacro:include filename=\"$(find pkg)/x.xacro\"/> -->\n<robot name=\"r\" {NS}>\n\
             <?xacro ${{not}} a leftover?>\n<link name=\"base\"><!-- <origin rpy=\"${{-M_PI/2}} 0 0\"/> --></link>\n</robot>\n"
        );
        assert_eq!(leftover(&text).unwrap(), None);
    }

    #[test]
    fn each_real_leftover_is_found_with_its_line_and_place() {
        let cases = [
            (
                format!("<robot {NS}>\n<xacro:include filename=\"a.xacro\"/>\n</robot>"),
                2,
                "<xacro:include>",
                "robot",
            ),
            (
                format!("<robot {NS}>\n<xacro:arg name=\"namespace\" default=\"\"/>\n</robot>"),
                2,
                "<xacro:arg>",
                "robot",
            ),
            (
                format!("<robot {NS}>\n<link name=\"a\">\n<xacro:wheel side=\"left\"/></link>\n</robot>"),
                3,
                "<xacro:wheel>",
                "link",
            ),
            (
                "<robot>\n<link name=\"a\"/>\n<joint name=\"${namespace}j\" type=\"fixed\"/>\n</robot>".into(),
                3,
                "${namespace}",
                "joint/@name",
            ),
            (
                "<robot>\n<link name=\"$(arg prefix)base\"/>\n</robot>".into(),
                2,
                "$(arg prefix)",
                "link/@name",
            ),
            (
                "<robot>\n<material>\n$(find pkg)/m</material>\n</robot>".into(),
                2,
                "$(find pkg)",
                "material/text()",
            ),
        ];
        for (text, line, construct, place) in cases {
            let l = leftover(&text)
                .unwrap()
                .unwrap_or_else(|| panic!("none found in {text}"));
            assert_eq!(
                (l.line, l.construct.as_str(), l.place.as_str()),
                (line, construct, place),
                "{text}"
            );
        }
        // The prefix used without its namespace declared.
        let l = leftover("<robot>\n\n<xacro:property name=\"a\" value=\"1\"/>\n</robot>")
            .unwrap()
            .unwrap();
        assert_eq!(l.line, 3);
    }

    #[test]
    fn arguments_parse_as_name_and_value() {
        assert_eq!(
            parse_arg("namespace:=tb3_").unwrap(),
            ("namespace".into(), "tb3_".into())
        );
        assert_eq!(parse_arg("empty:=").unwrap(), ("empty".into(), String::new()));
        assert!(parse_arg("novalue").is_err() && parse_arg(":=x").is_err());
    }
}
