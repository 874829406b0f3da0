//! YAML documents read with their size bounded before anything expands.
//!
//! A YAML alias stands for a whole copy of its anchored node, so a few
//! hundred bytes of nested aliases (the "billion laughs") expand into
//! gigabytes when a loader builds the tree. The text is therefore parsed
//! twice: once as a stream of events, counting the nodes the aliases would
//! make (an anchor's size is known when its node ends, so no copy is ever
//! made), and only when that count is within [`MAX_YAML_NODES`] into the
//! tree itself.

use crate::{Error, Result};
use std::collections::HashMap;
use std::path::Path;
use yaml_rust2::parser::{Event, MarkedEventReceiver, Parser};
use yaml_rust2::scanner::Marker;
use yaml_rust2::{Yaml, YamlLoader};

/// The largest YAML text read, in bytes (a controller file is a few KB).
pub const MAX_YAML_BYTES: usize = 1 << 20;
/// The most nodes its documents may hold with every alias expanded.
pub const MAX_YAML_NODES: u64 = 100_000;

/// The documents of `text`, refused before expansion when the text or
/// its expanded tree is too large; errors name `path` and the line.
///
/// ```
/// use std::path::Path;
/// let docs = gundamq::io::load_yaml("a: &x [1, 2]\nb: *x\n", Path::new("c.yaml")).unwrap();
/// assert_eq!(docs[0]["b"][1].as_i64(), Some(2));
/// let bomb = "a: &a [1,1,1,1,1,1,1,1,1,1]\nb: &b [*a,*a,*a,*a,*a,*a,*a,*a,*a,*a]\n\
///             c: &c [*b,*b,*b,*b,*b,*b,*b,*b,*b,*b]\nd: &d [*c,*c,*c,*c,*c,*c,*c,*c,*c,*c]\n\
///             e: [*d,*d,*d,*d,*d,*d,*d,*d,*d,*d]\n";
/// let err = gundamq::io::load_yaml(bomb, Path::new("c.yaml")).unwrap_err().to_string();
/// assert!(err.contains("c.yaml") && err.contains("aliases"), "{err}");
/// ```
pub fn load_yaml(text: &str, path: &Path) -> Result<Vec<Yaml>> {
    if text.len() > MAX_YAML_BYTES {
        return Err(Error::format(
            path,
            0,
            "yaml",
            format!(
                "{} bytes is more than the {MAX_YAML_BYTES} a YAML file here may hold",
                text.len()
            ),
        ));
    }
    let mut count = NodeCount::default();
    Parser::new_from_str(text)
        .load(&mut count, true)
        .map_err(|e| Error::format(path, e.marker().line(), "yaml", e.to_string()))?;
    if let Some(line) = count.over_at {
        return Err(Error::format(
            path,
            line,
            "yaml",
            format!(
                "its aliases expand to more than {MAX_YAML_NODES} nodes (an alias copies its whole anchored node); \
                 write the values out instead"
            ),
        ));
    }
    YamlLoader::load_from_str(text).map_err(|e| Error::format(path, e.marker().line(), "yaml", e.to_string()))
}

/// Counts the nodes of the expanded tree from the parser's events.
#[derive(Default)]
struct NodeCount {
    nodes: u64,
    /// Expanded size of each anchor, once its node has ended.
    anchors: HashMap<usize, u64>,
    /// Open collections: their anchor and the count at their start.
    open: Vec<(usize, u64)>,
    /// The line where the count first passed the bound.
    over_at: Option<usize>,
}

impl MarkedEventReceiver for NodeCount {
    fn on_event(&mut self, ev: Event, mark: Marker) {
        match ev {
            Event::Scalar(_, _, anchor, _) => {
                self.nodes += 1;
                if anchor > 0 {
                    self.anchors.insert(anchor, 1);
                }
            }
            Event::SequenceStart(anchor, _) | Event::MappingStart(anchor, _) => {
                self.open.push((anchor, self.nodes));
                self.nodes += 1;
            }
            Event::SequenceEnd | Event::MappingEnd => {
                if let Some((anchor, start)) = self.open.pop() {
                    if anchor > 0 {
                        self.anchors.insert(anchor, self.nodes - start);
                    }
                }
            }
            // An unknown anchor is the loader's error to report.
            Event::Alias(anchor) => self.nodes = self.nodes.saturating_add(*self.anchors.get(&anchor).unwrap_or(&1)),
            _ => {}
        }
        if self.nodes > MAX_YAML_NODES && self.over_at.is_none() {
            self.over_at = Some(mark.line());
        }
    }
}
