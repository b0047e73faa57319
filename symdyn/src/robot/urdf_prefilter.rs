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

/// What makes a URDF text unusable before `urdf-rs` sees it: it is not well-formed XML, its root is not a
/// `<robot>`, or a value the model reads is missing or unusable. Lines and columns are 1-based (columns count
/// characters).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub(crate) enum PrefilterError {
    /// The XML reader rejected the text (mismatched end tag, unclosed comment, bad attribute, unknown entity, …).
    #[error("malformed URDF: {message} at line {line}, column {column}")]
    Xml {
        /// The reader's message.
        message: String,
        /// Line of the problem.
        line: usize,
        /// Column of the problem.
        column: usize,
    },
    /// An element is still open at the end of the text (the innermost one is named).
    #[error(
        "malformed URDF: start tag `<{name}>` at line {line}, column {column} is not closed before the end of the file"
    )]
    Unclosed {
        /// Element name.
        name: String,
        /// Line of its start tag.
        line: usize,
        /// Column of its start tag.
        column: usize,
    },
    /// The text is a xacro file: its macros and properties must be expanded first.
    #[error(
        "this is a xacro file, not a URDF: `<{name}>` at line {line}, column {column}; expand it first \
         (`xacro FILE.urdf.xacro > FILE.urdf`, from the ROS package `xacro`) and give the expanded file"
    )]
    Xacro {
        /// The xacro element or the `${…}` expression met first.
        name: String,
        /// Its line.
        line: usize,
        /// Its column.
        column: usize,
    },
    /// The text has no element at all.
    #[error("malformed URDF: no `<robot>` element")]
    NoRoot,
    /// The root element is not `<robot>`.
    #[error("malformed URDF: the root element is `<{name}>`, not `<robot>`, at line {line}, column {column}")]
    NotRobot {
        /// Name of the root element.
        name: String,
        /// Line of its start tag.
        line: usize,
        /// Column of its start tag.
        column: usize,
    },
    /// A second element follows the closed root.
    #[error(
        "malformed URDF: a second root element `<{name}>` after the end of `<robot>` at line {line}, column {column}"
    )]
    SecondRoot {
        /// Name of the second element.
        name: String,
        /// Line of its start tag.
        line: usize,
        /// Column of its start tag.
        column: usize,
    },
    /// Text (not whitespace) outside the root element.
    #[error("malformed URDF: text outside the `<robot>` element at line {line}, column {column}")]
    TextOutsideRoot {
        /// Line where the text starts.
        line: usize,
        /// Column where the text starts.
        column: usize,
    },
    /// A value the model reads is missing or unusable: a number that does not parse or is not finite, a vector
    /// with the wrong number of entries, an unknown joint type, a missing required attribute.
    #[error("{owner}: {place}: {message} (line {line}, column {column})")]
    Value {
        /// The link or joint it belongs to: `joint "elbow"`, `link "l3"`.
        owner: String,
        /// The element and attribute: `<origin xyz>`, `<inertial><mass value>`.
        place: String,
        /// What is wrong.
        message: String,
        /// Line of the value (or of its element when the attribute is missing).
        line: usize,
        /// Column of the value.
        column: usize,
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
    /// The link or joint it is part of, for messages (`joint "elbow"`).
    owner: Option<String>,
    /// The elements from that link or joint down to it, for messages (`<inertial>`).
    path: String,
    /// The names of its kept children so far.
    children: Vec<Vec<u8>>,
}

/// The 1-based line of byte `offset` of `text`.
fn line_at(text: &str, offset: usize) -> usize {
    let end = offset.min(text.len());
    text.as_bytes()[..end].iter().filter(|&&b| b == b'\n').count() + 1
}

/// The 1-based line and column (in characters) of byte `offset` of `text`.
fn position_at(text: &str, offset: usize) -> (usize, usize) {
    let mut end = offset.min(text.len());
    while !text.is_char_boundary(end) {
        end -= 1;
    }
    let before = &text[..end];
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line_at(text, end), column)
}

/// Rewrites `text` to the elements and attributes the dynamic model reads (see the module docs). The result is
/// a well-formed document for `urdf-rs`, whose every kept number is finite and every kept vector has its length.
pub(crate) fn prefilter(text: &str) -> Result<String, PrefilterError> {
    let mut reader = Reader::from_str(text);
    let mut out = String::with_capacity(text.len() / 2);
    let mut open: Vec<Open> = Vec::new();
    let mut root_done = false;
    let mut version = (1, 0);
    loop {
        let offset = usize::try_from(reader.buffer_position()).unwrap_or(usize::MAX);
        let event = reader.read_event().map_err(|e| {
            let (line, column) = position_at(text, usize::try_from(reader.error_position()).unwrap_or(usize::MAX));
            PrefilterError::Xml { message: e.to_string(), line, column }
        })?;
        match event {
            Event::Start(ref tag) | Event::Empty(ref tag) => {
                let empty = matches!(event, Event::Empty(_));
                let name = tag.name();
                let element = String::from_utf8_lossy(name.as_ref()).into_owned();
                let (line, column) = position_at(text, offset);
                if element.starts_with("xacro:") {
                    return Err(PrefilterError::Xacro { name: element, line, column });
                }
                let kept = match open.last() {
                    None if root_done => return Err(PrefilterError::SecondRoot { name: element, line, column }),
                    None if name.as_ref() == b"robot" => Some((Place::Robot, ROBOT_ATTRIBUTES)),
                    None => return Err(PrefilterError::NotRobot { name: element, line, column }),
                    Some(parent) => parent.place.and_then(|p| kept_child(p, name.as_ref())),
                };
                let attributes = checked_attributes(text, offset, tag, kept.map_or(&[], |(_, a)| a), &reader)?;
                let mut owner = open.last().and_then(|o| o.owner.clone());
                let mut path = open.last().map_or_else(String::new, |o| o.path.clone());
                if let Some((place, _)) = kept {
                    match place {
                        Place::Robot => {
                            version = urdf_version(&attributes);
                        }
                        Place::Link | Place::Joint => {
                            let noun = if place == Place::Link { "link" } else { "joint" };
                            let named = attributes.iter().find(|(k, _)| *k == "name");
                            owner = Some(match named {
                                Some((_, n)) => format!("{noun} \"{n}\""),
                                None => format!("a {noun}"),
                            });
                            path.clear();
                        }
                        Place::Inertial | Place::Leaf => path.push_str(&format!("<{element}")),
                    }
                    let check = Check { text, offset, tag, element: &element, owner: owner.as_deref(), path: &path };
                    check.values(place, &attributes, version)?;
                    if place == Place::Inertial {
                        path.push('>');
                    }
                    write_start_tag(&mut out, tag, &attributes, empty);
                }
                if kept.is_some()
                    && let Some(parent) = open.last_mut()
                {
                    parent.children.push(name.as_ref().to_vec());
                }
                if empty {
                    if kept.is_some_and(|(p, _)| p == Place::Joint) {
                        let (line, column) = position_at(text, offset);
                        let owner = owner.unwrap_or_default();
                        let message = "has no `<parent>` and no `<child>`: a joint connects two links".to_string();
                        return Err(PrefilterError::Value { owner, place: "<joint>".into(), message, line, column });
                    }
                    root_done |= open.is_empty();
                } else {
                    open.push(Open {
                        name: element,
                        offset,
                        place: kept.map(|(p, _)| p),
                        owner,
                        path,
                        children: Vec::new(),
                    });
                }
            }
            Event::End(_) => {
                // quick-xml has checked that the name matches the innermost open element.
                if let Some(closed) = open.pop() {
                    if closed.place == Some(Place::Joint) {
                        for required in ["parent", "child"] {
                            if !closed.children.iter().any(|c| c == required.as_bytes()) {
                                let (line, column) = position_at(text, closed.offset);
                                return Err(PrefilterError::Value {
                                    owner: closed.owner.unwrap_or_default(),
                                    place: "<joint>".into(),
                                    message: format!("has no `<{required}>`: a joint connects two links"),
                                    line,
                                    column,
                                });
                            }
                        }
                    }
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
                let (line, column) = position_at(text, offset + skip);
                return Err(PrefilterError::TextOutsideRoot { line, column });
            }
            Event::CData(_) | Event::GeneralRef(_) if open.is_empty() => {
                let (line, column) = position_at(text, offset);
                return Err(PrefilterError::TextOutsideRoot { line, column });
            }
            Event::Eof => break,
            // Comments, processing instructions, the XML declaration, the document type and text inside elements:
            // nothing the model reads.
            _ => {}
        }
    }
    if let Some(unclosed) = open.pop() {
        let (line, column) = position_at(text, unclosed.offset);
        return Err(PrefilterError::Unclosed { name: unclosed.name, line, column });
    }
    if !root_done {
        return Err(PrefilterError::NoRoot);
    }
    Ok(out)
}

/// The URDF version of the `<robot>` attributes, as `urdf-rs` reads it: `major.minor`, 1.0 when missing or
/// malformed.
fn urdf_version(attributes: &[(&'static str, String)]) -> (u32, u32) {
    attributes
        .iter()
        .find(|(k, _)| *k == "version")
        .and_then(|(_, v)| {
            let (major, minor) = v.trim().split_once('.')?;
            Some((major.parse().ok()?, minor.parse().ok()?))
        })
        .unwrap_or((1, 0))
}

/// The joint types of URDF.
const JOINT_TYPES: [&str; 7] = ["revolute", "continuous", "prismatic", "fixed", "floating", "planar", "spherical"];

/// The checks of the values of one kept element.
struct Check<'c> {
    text: &'c str,
    /// Byte offset of the start tag.
    offset: usize,
    tag: &'c BytesStart<'c>,
    element: &'c str,
    /// The enclosing link or joint (`joint "elbow"`); `None` on the robot.
    owner: Option<&'c str>,
    /// The elements from the link or joint down to this one, without the closing `>`: `<inertial><mass`.
    path: &'c str,
}

impl Check<'_> {
    /// The error for attribute `key` (at its place in the tag, or the tag when it is missing).
    fn error(&self, key: &str, message: String) -> PrefilterError {
        let at = attribute_offset(self.tag, key).map_or(self.offset, |pos| self.offset + 1 + pos);
        let (line, column) = position_at(self.text, at);
        // A link's or joint's own attributes: the path below it is empty.
        let path = if self.path.is_empty() { format!("<{}", self.element) } else { self.path.to_string() };
        let place = if key.is_empty() { format!("{path}>") } else { format!("{path} {key}>") };
        PrefilterError::Value { owner: self.owner.unwrap_or("the robot").to_string(), place, message, line, column }
    }

    /// Checks the attributes the model reads: required ones present, numbers finite, vectors of their length,
    /// the joint type known.
    fn values(
        &self,
        place: Place,
        attributes: &[(&'static str, String)],
        version: (u32, u32),
    ) -> Result<(), PrefilterError> {
        let get = |key: &str| attributes.iter().find(|(k, _)| *k == key).map(|(_, v)| v.as_str());
        let required: &[&str] = match (place, self.element) {
            (Place::Link, _) => &["name"],
            (Place::Joint, _) => &["name", "type"],
            (Place::Leaf, "parent" | "child") => &["link"],
            (Place::Leaf, "mass") => &["value"],
            (Place::Leaf, "mimic") => &["joint"],
            // URDF before 1.2 requires the velocity of a limit (1.2 takes a missing one as unlimited).
            (Place::Leaf, "limit") if version < (1, 2) => &["velocity"],
            _ => &[],
        };
        for key in required {
            if get(key).is_none() {
                return Err(self.error("", format!("the attribute `{key}` is missing")));
            }
        }
        if let (Place::Joint, Some(kind)) = (place, get("type"))
            && !JOINT_TYPES.contains(&kind)
        {
            return Err(
                self.error("type", format!("`{kind}` is not a URDF joint type (one of {})", JOINT_TYPES.join(", ")))
            );
        }
        if place != Place::Leaf {
            return Ok(());
        }
        for (key, value) in attributes {
            let count = match (self.element, *key) {
                ("origin", "xyz" | "rpy") | ("axis", "xyz") => 3,
                // Read from URDF 1.1 on; older versions ignore it, like urdfdom.
                ("origin", "quat_xyzw") if version >= (1, 1) => 4,
                // Read from URDF 1.2 on.
                ("limit", "acceleration") if version < (1, 2) => continue,
                ("mass", "value") | ("inertia", _) | ("limit", _) | ("dynamics", _) => 1,
                ("mimic", "multiplier" | "offset") => 1,
                _ => continue,
            };
            self.numbers(key, value, count)?;
        }
        Ok(())
    }

    /// Checks that `value` of attribute `key` is `count` finite numbers separated by whitespace.
    fn numbers(&self, key: &str, value: &str, count: usize) -> Result<(), PrefilterError> {
        let entries: Vec<&str> = value.split_whitespace().collect();
        let want = if count == 1 { "one number".to_string() } else { format!("{count} numbers") };
        if entries.len() != count {
            let got = match entries.len() {
                0 => "nothing".to_string(),
                1 => "1 number".to_string(),
                n => format!("{n} numbers"),
            };
            return Err(self.error(key, format!("`{value}` has {got}, want {want}")));
        }
        for (k, entry) in entries.iter().enumerate() {
            let which = if count == 1 { String::new() } else { format!("entry {} of `{value}`: ", k + 1) };
            match entry.parse::<f64>() {
                Ok(x) if super::is_usable_number(x) => {}
                Ok(x) if x.is_finite() => {
                    return Err(self.error(
                        key,
                        format!(
                            "{which}`{entry}` is too large (magnitude beyond {:e}, which no physical robot has)",
                            super::MAX_MAGNITUDE
                        ),
                    ));
                }
                Ok(_) if entry.to_ascii_lowercase().contains("nan") || entry.to_ascii_lowercase().contains("inf") => {
                    return Err(self.error(key, format!("{which}`{entry}` is not a finite number")));
                }
                Ok(_) => {
                    return Err(
                        self.error(key, format!("{which}`{entry}` overflows (beyond ±1.8e308): not a finite number"))
                    );
                }
                Err(_) if entry.contains("${") => {
                    return Err(self.error(
                        key,
                        format!(
                            "{which}`{entry}` is a xacro expression, not a number: expand the file with `xacro` first \
                             (`xacro FILE.urdf.xacro > FILE.urdf`)"
                        ),
                    ));
                }
                Err(_) => return Err(self.error(key, format!("{which}`{entry}` is not a number"))),
            }
        }
        Ok(())
    }
}

/// The position of attribute `key` in the content of `tag` (after the `<`), if it is there.
fn attribute_offset(tag: &BytesStart<'_>, key: &str) -> Option<usize> {
    if key.is_empty() {
        return None;
    }
    let content: &[u8] = tag;
    let key = key.as_bytes();
    let mut from = 0;
    while let Some(found) = content.get(from..)?.windows(key.len()).position(|w| w == key) {
        let at = from + found;
        let before_ok = at > 0 && content[at - 1].is_ascii_whitespace();
        let after = content[at + key.len()..].iter().find(|b| !b.is_ascii_whitespace());
        if before_ok && after == Some(&b'=') {
            return Some(at);
        }
        from = at + 1;
    }
    None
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
        let value = attribute.decode_and_unescape_value(reader.decoder()).map_err(|e| {
            let at = attribute_offset(tag, key).map_or(offset, |pos| offset + 1 + pos);
            let (line, column) = position_at(text, at);
            PrefilterError::Xml {
                message: format!("attribute `{key}` of `<{}>`: {e}", String::from_utf8_lossy(tag.name().as_ref())),
                line,
                column,
            }
        })?;
        kept.push((key, value.into_owned()));
    }
    Ok(kept)
}

/// The error for a malformed attribute of `tag`, whose start tag begins at byte `offset` of `text`.
fn attribute_error(text: &str, offset: usize, tag: &BytesStart<'_>, error: AttrError) -> PrefilterError {
    let element = String::from_utf8_lossy(tag.name().as_ref()).into_owned();
    // quick-xml counts positions from the first byte after `<`.
    let at = |pos: usize| position_at(text, offset + 1 + pos);
    let (what, (line, column)) = match error {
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
    PrefilterError::Xml { message: format!("in `<{element}>`: {what}"), line, column }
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
