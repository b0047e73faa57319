//! URDF prefilter: reduces a URDF text to the elements the dynamic model reads before `urdf-rs` parses it.
//!
//! `urdf-rs` deserializes everything it knows (visuals, collisions, materials, safety controllers) with strict
//! types, so a vendor file with an empty `<texture/>` or a two-number mesh scale fails to load although none of it
//! enters the dynamics. [`prefilter`] reads the text with `quick-xml` and writes a new document that holds only
//! - the root `<robot>` with its `name` and `version`;
//! - each `<link>` directly below it, with its `name` and its `<inertial>` (`<origin xyz rpy quat_xyzw>`,
//!   `<mass value>`, `<inertia ixx … izz>`);
//! - each `<joint>` directly below it, with its `name` and `type` and the children `<origin xyz rpy quat_xyzw>`,
//!   `<parent link>`, `<child link>`, `<axis xyz>`, `<limit lower upper velocity acceleration>`,
//!   `<dynamics damping friction>`, `<mimic joint multiplier offset>`.
//!
//! Everything else is dropped with its whole subtree: other elements (at any depth, including `<joint>` inside
//! `<transmission>` or `<ros2_control>` and `<link>` inside `<gazebo>`), other attributes (`effort`,
//! `deceleration`, `jerk`, namespace declarations, prefixed attributes), text, comments, processing instructions
//! and the document type. The kept attribute values are copied unchanged (unescaped, then escaped again), so every
//! dynamics-relevant requirement of `urdf-rs` (a `<limit>` without `velocity` in URDF 1.0, an unknown joint type, a
//! number that does not parse) still applies.
//!
//! The whole text must still be well-formed XML: a mismatched or unclosed tag, a broken attribute, a second root
//! element or text outside the root is a [`PrefilterError`] with the line where the problem is.

use quick_xml::Reader;
use quick_xml::events::attributes::AttrError;
use quick_xml::events::{BytesStart, Event};

/// What makes a URDF text unusable before `urdf-rs` sees it: it is not well-formed XML, or its root is not a
/// `<robot>`. Lines are 1-based.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub(crate) enum PrefilterError {
    /// The XML reader rejected the text (mismatched end tag, unclosed comment, bad attribute, unknown entity, …).
    #[error("{message} at line {line}")]
    Xml {
        /// The reader's message.
        message: String,
        /// Line of the problem.
        line: usize,
    },
    /// An element is still open at the end of the text (the innermost one is named).
    #[error("start tag `<{name}>` at line {line} is not closed before the end of the file")]
    Unclosed {
        /// Element name.
        name: String,
        /// Line of its start tag.
        line: usize,
    },
    /// The text has no element at all.
    #[error("no `<robot>` element")]
    NoRoot,
    /// The root element is not `<robot>`.
    #[error("the root element is `<{name}>`, not `<robot>`, at line {line}")]
    NotRobot {
        /// Name of the root element.
        name: String,
        /// Line of its start tag.
        line: usize,
    },
    /// A second element follows the closed root.
    #[error("a second root element `<{name}>` after the end of `<robot>` at line {line}")]
    SecondRoot {
        /// Name of the second element.
        name: String,
        /// Line of its start tag.
        line: usize,
    },
    /// Text (not whitespace) outside the root element.
    #[error("text outside the `<robot>` element at line {line}")]
    TextOutsideRoot {
        /// Line where the text starts.
        line: usize,
    },
}

/// Where a kept element sits in the URDF tree; decides which of its children are kept.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Place {
    /// The `<robot>` element.
    Robot,
    /// A `<link>` of the robot.
    Link,
    /// The `<inertial>` of a link.
    Inertial,
    /// A `<joint>` of the robot.
    Joint,
    /// An element that keeps attributes only (`<origin>`, `<mass>`, `<limit>`, …).
    Leaf,
}

/// The attributes kept on the root `<robot>`.
const ROBOT_ATTRIBUTES: &[&str] = &["name", "version"];

/// If the child `name` of an element at `parent` is kept: its place and the attributes kept on it.
fn kept_child(parent: Place, name: &[u8]) -> Option<(Place, &'static [&'static str])> {
    use Place::*;
    let kept: (Place, &'static [&'static str]) = match (parent, name) {
        (Robot, b"link") => (Link, &["name"]),
        (Robot, b"joint") => (Joint, &["name", "type"]),
        (Link, b"inertial") => (Inertial, &[]),
        (Inertial | Joint, b"origin") => (Leaf, &["xyz", "rpy", "quat_xyzw"]),
        (Inertial, b"mass") => (Leaf, &["value"]),
        (Inertial, b"inertia") => (Leaf, &["ixx", "ixy", "ixz", "iyy", "iyz", "izz"]),
        (Joint, b"parent" | b"child") => (Leaf, &["link"]),
        (Joint, b"axis") => (Leaf, &["xyz"]),
        (Joint, b"limit") => (Leaf, &["lower", "upper", "velocity", "acceleration"]),
        (Joint, b"dynamics") => (Leaf, &["damping", "friction"]),
        (Joint, b"mimic") => (Leaf, &["joint", "multiplier", "offset"]),
        _ => return None,
    };
    Some(kept)
}

/// An element whose end tag has not been read yet.
struct Open {
    /// Element name (for the message when it is never closed).
    name: String,
    /// Byte offset of its start tag.
    offset: usize,
    /// The place of its children when it is kept; `None` inside a dropped subtree.
    place: Option<Place>,
}

/// The 1-based line of byte `offset` of `text`.
fn line_at(text: &str, offset: usize) -> usize {
    let end = offset.min(text.len());
    text.as_bytes()[..end].iter().filter(|&&b| b == b'\n').count() + 1
}

/// Rewrites `text` to the elements and attributes the dynamic model reads (see the module docs). The result is
/// a well-formed document for `urdf-rs`.
pub(crate) fn prefilter(text: &str) -> Result<String, PrefilterError> {
    let mut reader = Reader::from_str(text);
    let mut out = String::with_capacity(text.len() / 2);
    let mut open: Vec<Open> = Vec::new();
    let mut root_done = false;
    loop {
        let offset = usize::try_from(reader.buffer_position()).unwrap_or(usize::MAX);
        let event = reader.read_event().map_err(|e| PrefilterError::Xml {
            message: e.to_string(),
            line: line_at(text, usize::try_from(reader.error_position()).unwrap_or(usize::MAX)),
        })?;
        match event {
            Event::Start(ref tag) | Event::Empty(ref tag) => {
                let empty = matches!(event, Event::Empty(_));
                let name = tag.name();
                let line = || line_at(text, offset);
                let kept = match open.last() {
                    None if root_done => {
                        let name = String::from_utf8_lossy(name.as_ref()).into_owned();
                        return Err(PrefilterError::SecondRoot { name, line: line() });
                    }
                    None if name.as_ref() == b"robot" => Some((Place::Robot, ROBOT_ATTRIBUTES)),
                    None => {
                        let name = String::from_utf8_lossy(name.as_ref()).into_owned();
                        return Err(PrefilterError::NotRobot { name, line: line() });
                    }
                    Some(parent) => parent.place.and_then(|p| kept_child(p, name.as_ref())),
                };
                let attributes = checked_attributes(text, offset, tag, kept.map_or(&[], |(_, a)| a), &reader)?;
                if kept.is_some() {
                    write_start_tag(&mut out, tag, &attributes, empty);
                }
                if empty {
                    root_done |= open.is_empty();
                } else {
                    open.push(Open {
                        name: String::from_utf8_lossy(name.as_ref()).into_owned(),
                        offset,
                        place: kept.map(|(p, _)| p),
                    });
                }
            }
            Event::End(_) => {
                // quick-xml has checked that the name matches the innermost open element.
                if let Some(closed) = open.pop() {
                    if closed.place.is_some() {
                        out.push_str("</");
                        out.push_str(&closed.name);
                        out.push_str(">\n");
                    }
                    root_done |= open.is_empty();
                }
            }
            Event::Text(ref t) if open.is_empty() && !t.iter().all(u8::is_ascii_whitespace) => {
                let skip = t.iter().take_while(|b| b.is_ascii_whitespace()).count();
                return Err(PrefilterError::TextOutsideRoot { line: line_at(text, offset + skip) });
            }
            Event::CData(_) | Event::GeneralRef(_) if open.is_empty() => {
                return Err(PrefilterError::TextOutsideRoot { line: line_at(text, offset) });
            }
            Event::Eof => break,
            // Comments, processing instructions, the XML declaration, the document type and text inside elements:
            // nothing the model reads.
            _ => {}
        }
    }
    if let Some(unclosed) = open.pop() {
        return Err(PrefilterError::Unclosed { name: unclosed.name, line: line_at(text, unclosed.offset) });
    }
    if !root_done {
        return Err(PrefilterError::NoRoot);
    }
    Ok(out)
}

/// Checks every attribute of `tag` (at byte `offset` of `text`) and returns the unescaped values of those named in
/// `keep`, in file order. Dropped elements are checked too: a broken attribute is broken XML wherever it is.
fn checked_attributes(
    text: &str,
    offset: usize,
    tag: &BytesStart<'_>,
    keep: &[&'static str],
    reader: &Reader<&[u8]>,
) -> Result<Vec<(&'static str, String)>, PrefilterError> {
    let mut kept = Vec::new();
    for attribute in tag.attributes() {
        let attribute = attribute.map_err(|e| attribute_error(text, offset, tag, e))?;
        let Some(&key) = keep.iter().find(|k| k.as_bytes() == attribute.key.as_ref()) else { continue };
        let value = attribute.decode_and_unescape_value(reader.decoder()).map_err(|e| PrefilterError::Xml {
            message: format!("attribute `{key}` of `<{}>`: {e}", String::from_utf8_lossy(tag.name().as_ref())),
            line: line_at(text, offset),
        })?;
        kept.push((key, value.into_owned()));
    }
    Ok(kept)
}

/// The error for a malformed attribute of `tag`, whose start tag begins at byte `offset` of `text`.
fn attribute_error(text: &str, offset: usize, tag: &BytesStart<'_>, error: AttrError) -> PrefilterError {
    let element = String::from_utf8_lossy(tag.name().as_ref()).into_owned();
    // quick-xml counts positions from the first byte after `<`.
    let at = |pos: usize| line_at(text, offset + 1 + pos);
    let (what, line) = match error {
        AttrError::ExpectedEq(pos) => ("an attribute name must be followed by `=`".to_string(), at(pos)),
        AttrError::ExpectedValue(pos) => ("`=` must be followed by an attribute value".to_string(), at(pos)),
        AttrError::UnquotedValue(pos) => ("an attribute value must be enclosed in `\"` or `'`".to_string(), at(pos)),
        AttrError::ExpectedQuote(pos, quote) => {
            (format!("an attribute value misses its closing quote `{}`", quote as char), at(pos))
        }
        AttrError::Duplicated(pos, _) => {
            let content: &[u8] = tag;
            let rest = content.get(pos..).unwrap_or_default();
            let end = rest.iter().position(|b| *b == b'=' || b.is_ascii_whitespace()).unwrap_or(rest.len());
            (format!("attribute `{}` is given twice", String::from_utf8_lossy(&rest[..end])), at(pos))
        }
    };
    PrefilterError::Xml { message: format!("in `<{element}>`: {what}"), line }
}

/// Writes the start tag (or empty-element tag) of `tag` with the kept `attributes`.
fn write_start_tag(out: &mut String, tag: &BytesStart<'_>, attributes: &[(&'static str, String)], empty: bool) {
    out.push('<');
    out.push_str(&String::from_utf8_lossy(tag.name().as_ref()));
    for (key, value) in attributes {
        out.push(' ');
        out.push_str(key);
        out.push_str("=\"");
        escape_into(out, value);
        out.push('"');
    }
    out.push_str(if empty { "/>\n" } else { ">\n" });
}

/// Appends `value` escaped for a double-quoted attribute; tabs and line breaks as character references, so that
/// attribute-value normalization in the next parser leaves them as they were.
fn escape_into(out: &mut String, value: &str) {
    for c in value.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\t' => out.push_str("&#9;"),
            '\n' => out.push_str("&#10;"),
            '\r' => out.push_str("&#13;"),
            c => out.push(c),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `urdf-rs`'s reading of a file without the parts the prefilter drops, as text.
    fn dynamics_of_unfiltered(text: &str) -> String {
        let mut robot = urdf_rs::read_from_string(text).expect("urdf-rs reads the unfiltered file");
        robot.materials.clear();
        for link in &mut robot.links {
            link.visual.clear();
            link.collision.clear();
        }
        for joint in &mut robot.joints {
            joint.limit.effort = 0.0;
            joint.limit.deceleration = joint.limit.acceleration;
            joint.limit.jerk = f64::INFINITY;
            joint.calibration = None;
            joint.safety_controller = None;
        }
        format!("{robot:?}")
    }

    #[test]
    fn links_inertials_and_joints_are_kept_exactly() {
        for (file, text) in [
            ("puma560.urdf", include_str!("../../../robots/descriptions/puma560.urdf")),
            ("arm3.urdf", include_str!("../../tests/data/urdf/arm3.urdf")),
        ] {
            let filtered = prefilter(text).unwrap_or_else(|e| panic!("{file}: {e}"));
            let got = format!("{:?}", urdf_rs::read_from_string(&filtered).expect("urdf-rs reads the filtered file"));
            assert_eq!(got, dynamics_of_unfiltered(text), "{file}");
        }
    }

    #[test]
    fn only_what_the_model_reads_is_written() {
        let text = r#"<?xml version="1.0"?>
<!-- generated -->
<robot name="r" version="1.0" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <material name="grey"><texture/></material>
  <link name="a" xacro:tag="x">
    <visual><geometry><mesh filename="package://a.dae" scale="1"/></geometry></visual>
    <inertial><origin xyz="0 0 1"/><mass value="1"/><?pi?><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
  </link>
  <joint name="j" type="revolute">
    <parent link="a"/><child link="b"/>
    <limit effort="" lower="-1" upper="1" velocity="2" jerk="9"/>
    <safety_controller k_position="1"/>
  </joint>
  <gazebo><link name="c"/><joint name="k"/></gazebo>
  <link name="b"/>
</robot>
"#;
        let want = r#"<robot name="r" version="1.0">
<link name="a">
<inertial>
<origin xyz="0 0 1"/>
<mass value="1"/>
<inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/>
</inertial>
</link>
<joint name="j" type="revolute">
<parent link="a"/>
<child link="b"/>
<limit lower="-1" upper="1" velocity="2"/>
</joint>
<link name="b"/>
</robot>
"#;
        assert_eq!(prefilter(text).as_deref(), Ok(want));
    }

    #[test]
    fn kept_values_are_escaped_again() {
        let text = "<robot name='say \"a&amp;b\" &lt;&#10;'/>";
        assert_eq!(prefilter(text).as_deref(), Ok("<robot name=\"say &quot;a&amp;b&quot; &lt;&#10;\"/>\n"));
    }

    #[test]
    fn lines_count_from_one() {
        assert_eq!(line_at("a\nb\nc", 0), 1);
        assert_eq!(line_at("a\nb\nc", 2), 2);
        assert_eq!(line_at("a\nb\nc", 99), 3);
    }
}
