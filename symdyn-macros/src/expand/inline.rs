//! The inline DH table of `robot_model!(Name { … })`: translated to the TOML description format and parsed by
//! [`Robot::from_toml_str`], with every error mapped back to the span of the key or value at fault.
//!
//! The table mirrors the TOML format (`symdyn::robot::toml_format`): the robot-level keys are the same, the
//! `[[joint]]` list is `joints: [revolute { … }, prismatic { … }]`, and the `[joint.link]` keys sit in the joint
//! (`mass`, `com`, `inertia`, and `link_name` for the link's name). Values are Rust tokens: numbers, strings,
//! bare words for the enumerations (`standard`, `com`, `motor`, `armature`), `[…]` arrays, `{ key: value }` tables,
//! and angle expressions written as tokens (`-pi/2`, `3*pi/4`, `90deg`).
//!
//! The TOML text is written one key per line while recording, for each key and value, the line and the columns it
//! occupies and the tokens it came from; a syntax or schema error of the parser (which gives a line and a column)
//! then points at the innermost recorded token, and a field error (which names a joint and a field path) at the
//! value of that field.

use proc_macro2::{Delimiter, Group, Ident, Spacing, TokenStream, TokenTree};
use quote::{ToTokens, quote};
use syn::ext::IdentExt;

use symdyn::robot::{DescriptionError, Robot};

/// The robot-level keys of the inline table.
const ROBOT_KEYS: &[&str] = &["name", "description", "convention", "gravity", "drive_terms", "tool", "joints"];
/// The keys of one joint: its own, then those of the link it moves.
const JOINT_KEYS: &[&str] = &[
    "name",
    "a",
    "alpha",
    "d",
    "theta",
    "position_limits",
    "velocity_limit",
    "acceleration_limit",
    "drive",
    "link_name",
    "mass",
    "com",
    "inertia",
];
/// The joint types.
const JOINT_TYPES: &[&str] = &["revolute", "prismatic"];

/// A value of the table, with the tokens it was written with.
#[derive(Debug, Clone)]
struct Value {
    kind: Kind,
    tokens: TokenStream,
}

#[derive(Debug, Clone)]
enum Kind {
    /// A number in TOML syntax.
    Number(String),
    /// A string literal.
    Str(String),
    /// `true` or `false`.
    Bool(bool),
    /// A bare identifier, written as a TOML string (`standard`, `com`, `armature`).
    Word(String),
    /// Any other tokens, written as a TOML string (`-pi/2`, `90deg`); the description parser judges them.
    Expr(String),
    /// `[a, b, …]`.
    Array(Vec<Value>),
    /// `{ key: value, … }`.
    Table(Vec<Entry>),
    /// `tag { key: value, … }` (a joint).
    Tagged(Ident, Vec<Entry>),
    /// A value that could not be read (already reported).
    Invalid,
}

#[derive(Debug, Clone)]
struct Entry {
    key: Ident,
    value: Value,
}

impl Entry {
    fn name(&self) -> String {
        self.key.unraw().to_string()
    }
}

fn list(names: &[&str]) -> String {
    names.iter().map(|n| format!("`{n}`")).collect::<Vec<_>>().join(", ")
}

/// Splits a token stream at its top-level commas (a trailing comma gives no empty last part).
fn split_commas(stream: TokenStream) -> Vec<(Vec<TokenTree>, Option<TokenTree>)> {
    let mut parts = Vec::new();
    let mut current = Vec::new();
    for tt in stream {
        match &tt {
            TokenTree::Punct(p) if p.as_char() == ',' => parts.push((std::mem::take(&mut current), Some(tt))),
            _ => current.push(tt),
        }
    }
    if !current.is_empty() {
        parts.push((current, None));
    }
    parts
}

/// Reads `key: value, …`.
fn parse_entries(stream: TokenStream, errors: &mut Vec<syn::Error>) -> Vec<Entry> {
    let mut entries = Vec::new();
    for (tokens, comma) in split_commas(stream) {
        let mut it = tokens.into_iter();
        let Some(first) = it.next() else {
            if let Some(comma) = comma {
                errors.push(syn::Error::new_spanned(comma, "unexpected `,`: expected `key: value`"));
            }
            continue;
        };
        let key = match first {
            TokenTree::Ident(key) => key,
            other => {
                errors.push(syn::Error::new_spanned(other, "expected a key: write `key: value`"));
                continue;
            }
        };
        match it.next() {
            Some(TokenTree::Punct(p)) if p.as_char() == ':' && p.spacing() == Spacing::Alone => {}
            Some(TokenTree::Punct(p)) if p.as_char() == '=' => {
                errors.push(syn::Error::new_spanned(p, format!("write `{key}: value` (a colon, not `=`)")));
                continue;
            }
            Some(other) => {
                errors.push(syn::Error::new_spanned(other, format!("expected `:` after `{key}`")));
                continue;
            }
            None => {
                errors.push(syn::Error::new_spanned(&key, format!("`{key}` needs a value: write `{key}: value`")));
                continue;
            }
        }
        let rest: Vec<TokenTree> = it.collect();
        if rest.is_empty() {
            errors.push(syn::Error::new_spanned(&key, format!("`{key}` needs a value after the colon")));
            continue;
        }
        let value = parse_value(rest, errors);
        entries.push(Entry { key, value });
    }
    entries
}

/// The TOML text of a number literal (`None` for a literal that is not a number).
fn number(lit: &syn::Lit) -> Result<Option<String>, String> {
    let float = |digits: f64| {
        if digits.is_finite() { Ok(Some(format!("{digits:?}"))) } else { Err("the number is out of range".to_string()) }
    };
    match lit {
        syn::Lit::Int(i) if matches!(i.suffix(), "" | "f64" | "f32") => match i.base10_parse::<i64>() {
            Ok(v) if i.suffix().is_empty() => Ok(Some(v.to_string())),
            _ => float(i.base10_parse::<f64>().map_err(|e| e.to_string())?),
        },
        syn::Lit::Float(f) if matches!(f.suffix(), "" | "f64" | "f32") => {
            float(f.base10_parse::<f64>().map_err(|e| e.to_string())?)
        }
        _ => Ok(None),
    }
}

fn expr(tokens: &TokenStream) -> Kind {
    Kind::Expr(tokens.to_string())
}

fn parse_value(tokens: Vec<TokenTree>, errors: &mut Vec<syn::Error>) -> Value {
    let stream: TokenStream = tokens.iter().cloned().collect();
    let kind = match tokens.as_slice() {
        [TokenTree::Literal(l)] => match syn::Lit::new(l.clone()) {
            syn::Lit::Str(s) if s.suffix().is_empty() => Kind::Str(s.value()),
            lit @ (syn::Lit::Int(_) | syn::Lit::Float(_)) => match number(&lit) {
                Ok(Some(text)) => Kind::Number(text),
                // `90deg`, `2pi`: an angle expression for the description parser.
                Ok(None) => expr(&stream),
                Err(message) => {
                    errors.push(syn::Error::new_spanned(l, message));
                    Kind::Invalid
                }
            },
            _ => {
                errors.push(syn::Error::new_spanned(l, "expected a number, a string, a word, `[…]` or `{ … }`"));
                Kind::Invalid
            }
        },
        [TokenTree::Punct(minus), TokenTree::Literal(l)] if minus.as_char() == '-' => {
            match number(&syn::Lit::new(l.clone())) {
                Ok(Some(text)) => Kind::Number(format!("-{text}")),
                Ok(None) => expr(&stream),
                Err(message) => {
                    errors.push(syn::Error::new_spanned(l, message));
                    Kind::Invalid
                }
            }
        }
        [TokenTree::Ident(i)] if i == "true" || i == "false" => Kind::Bool(i == "true"),
        [TokenTree::Ident(i)] => Kind::Word(i.unraw().to_string()),
        [TokenTree::Group(g)] if g.delimiter() == Delimiter::Bracket => {
            let mut items = Vec::new();
            for (part, comma) in split_commas(g.stream()) {
                if part.is_empty() {
                    if let Some(comma) = comma {
                        errors.push(syn::Error::new_spanned(comma, "unexpected `,`: expected a value"));
                    }
                    continue;
                }
                items.push(parse_value(part, errors));
            }
            Kind::Array(items)
        }
        [TokenTree::Group(g)] if g.delimiter() == Delimiter::Brace => Kind::Table(parse_entries(g.stream(), errors)),
        [TokenTree::Ident(tag), TokenTree::Group(g)] if g.delimiter() == Delimiter::Brace => {
            Kind::Tagged(tag.clone(), parse_entries(g.stream(), errors))
        }
        _ => expr(&stream),
    };
    Value { kind, tokens: stream }
}

/// A written stretch of the TOML text and the tokens it came from.
#[derive(Debug, Clone)]
struct Rec {
    line: usize,
    start: usize,
    end: usize,
    tokens: TokenStream,
    label: String,
}

/// A field path of the TOML format (`link.mass` of joint 2) and the tokens that gave it.
#[derive(Debug, Clone)]
struct FieldRec {
    /// 1-based joint number; 0 for the robot level.
    joint: usize,
    path: String,
    tokens: TokenStream,
    label: String,
}

/// The TOML text being written, with what each part of it came from.
struct Writer {
    text: String,
    line: usize,
    col: usize,
    recs: Vec<Rec>,
    fields: Vec<FieldRec>,
    errors: Vec<syn::Error>,
}

fn quoted(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if c.is_control() => out.push_str(&format!("\\u{:04X}", c as u32)),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// What a value is called in messages: ``joint 2, `mass` `` or `` `gravity` ``.
fn label(joint: usize, user_path: &str) -> String {
    match (joint, user_path.is_empty()) {
        (0, _) => format!("`{user_path}`"),
        (j, true) => format!("joint {j}"),
        (j, false) => format!("joint {j}, `{user_path}`"),
    }
}

impl Writer {
    fn new() -> Self {
        Writer { text: String::new(), line: 1, col: 1, recs: Vec::new(), fields: Vec::new(), errors: Vec::new() }
    }

    fn push(&mut self, s: &str) {
        for c in s.chars() {
            if c == '\n' {
                self.line += 1;
                self.col = 1;
            } else {
                self.col += 1;
            }
        }
        self.text.push_str(s);
    }

    /// Records the text written since column `start` of the current line as coming from `tokens`.
    fn record(&mut self, start: usize, tokens: &TokenStream, label: String) {
        self.recs.push(Rec { line: self.line, start, end: self.col, tokens: tokens.clone(), label });
    }

    fn field(&mut self, joint: usize, path: &str, tokens: &TokenStream, user_path: &str) {
        self.fields.push(FieldRec {
            joint,
            path: path.to_string(),
            tokens: tokens.clone(),
            label: user_path.to_string(),
        });
    }

    /// A header line (`[[joint]]`, `[joint.link]`) standing for `tokens`.
    fn header(&mut self, header: &str, tokens: &TokenStream, label: String) {
        let start = self.col;
        self.push(header);
        self.record(start, tokens, label);
        self.push("\n");
    }

    /// `key = value` on its own line.
    fn key_value(&mut self, key: &str, value: &Value, joint: usize, path: &str, user_path: &str) {
        self.push(key);
        self.push(" = ");
        self.value(value, joint, path, user_path);
        self.push("\n");
    }

    fn value(&mut self, value: &Value, joint: usize, path: &str, user_path: &str) {
        let start = self.col;
        self.field(joint, path, &value.tokens, user_path);
        match &value.kind {
            Kind::Number(text) => self.push(text),
            Kind::Str(s) | Kind::Word(s) | Kind::Expr(s) => self.push(&quoted(s)),
            Kind::Bool(b) => self.push(if *b { "true" } else { "false" }),
            Kind::Array(items) => {
                self.push("[");
                for (i, item) in items.iter().enumerate() {
                    if i > 0 {
                        self.push(", ");
                    }
                    self.value(item, joint, &format!("{path}.{i}"), &format!("{user_path}[{i}]"));
                }
                self.push("]");
            }
            Kind::Table(entries) => {
                self.push("{ ");
                for (i, e) in entries.iter().enumerate() {
                    if i > 0 {
                        self.push(", ");
                    }
                    let key = e.name();
                    let (p, u) = (format!("{path}.{key}"), format!("{user_path}.{key}"));
                    let key_start = self.col;
                    self.push(&quoted(&key));
                    self.record(key_start, &e.key.to_token_stream(), label(joint, &u));
                    self.push(" = ");
                    self.value(&e.value, joint, &p, &u);
                }
                self.push(" }");
            }
            Kind::Tagged(tag, _) => {
                self.errors.push(syn::Error::new_spanned(
                    &value.tokens,
                    format!("unexpected `{tag} {{ … }}`: a joint belongs in the `joints` list"),
                ));
                self.push("0");
            }
            Kind::Invalid => self.push("0"),
        }
        self.record(start, &value.tokens, label(joint, user_path));
    }
}

/// Checks the keys of a table: each known and given once.
fn check_keys<'a>(
    entries: &'a [Entry],
    allowed: &[&'static str],
    what: &str,
    errors: &mut Vec<syn::Error>,
) -> Vec<(&'static str, &'a Entry)> {
    let mut seen: Vec<(String, &Entry)> = Vec::new();
    for e in entries {
        let name = e.name();
        if !allowed.contains(&name.as_str()) {
            errors.push(syn::Error::new_spanned(
                &e.key,
                format!("unknown key `{name}` {what}: the keys are {}", list(allowed)),
            ));
        } else if seen.iter().any(|(n, _)| *n == name) {
            errors.push(syn::Error::new_spanned(&e.key, format!("`{name}` is given twice")));
        } else {
            seen.push((name, e));
        }
    }
    seen.into_iter().filter_map(|(n, e)| allowed.iter().find(|a| **a == n).map(|a| (*a, e))).collect()
}

fn get<'a>(entries: &[(&str, &'a Entry)], key: &str) -> Option<&'a Entry> {
    entries.iter().find(|(k, _)| *k == key).map(|(_, e)| *e)
}

/// The TOML description of an inline table, and where its parts came from.
struct Translation {
    text: String,
    recs: Vec<Rec>,
    fields: Vec<FieldRec>,
    /// The whole table (type name and braces), for errors that belong to no single token.
    whole: TokenStream,
}

fn translate(type_name: &Ident, table: &Group) -> Result<Translation, syn::Error> {
    let whole = quote!(#type_name #table);
    let mut errors = Vec::new();
    let entries = parse_entries(table.stream(), &mut errors);
    let top = check_keys(&entries, ROBOT_KEYS, "in the robot table", &mut errors);
    let mut w = Writer::new();
    w.push(&format!("# robot_model!({type_name} {{ … }})\n"));

    match get(&top, "name") {
        Some(e) => w.key_value("name", &e.value, 0, "name", "name"),
        None => {
            let value = Value { kind: Kind::Str(type_name.unraw().to_string()), tokens: type_name.to_token_stream() };
            w.key_value("name", &value, 0, "name", "name");
        }
    }
    for key in ["description", "convention", "gravity", "drive_terms", "tool"] {
        if let Some(e) = get(&top, key) {
            w.key_value(key, &e.value, 0, key, key);
        }
    }

    match get(&top, "joints") {
        None => errors.push(syn::Error::new_spanned(
            &whole,
            "the table needs its joints: `joints: [revolute { a: …, alpha: …, d: …, mass: …, inertia: … }, …]`",
        )),
        Some(e) => match &e.value.kind {
            Kind::Array(joints) if !joints.is_empty() => {
                for (i, joint) in joints.iter().enumerate() {
                    write_joint(&mut w, i + 1, joint, &mut errors);
                }
            }
            Kind::Array(_) => {
                errors.push(syn::Error::new_spanned(&e.value.tokens, "a robot needs at least one joint"));
            }
            _ => errors.push(syn::Error::new_spanned(
                &e.value.tokens,
                "`joints` is a list: `[revolute { … }, prismatic { … }]`",
            )),
        },
    }

    errors.append(&mut w.errors);
    match combine(errors) {
        Some(e) => Err(e),
        None => Ok(Translation { text: w.text, recs: w.recs, fields: w.fields, whole }),
    }
}

fn write_joint(w: &mut Writer, j: usize, joint: &Value, errors: &mut Vec<syn::Error>) {
    let Kind::Tagged(tag, entries) = &joint.kind else {
        if !matches!(joint.kind, Kind::Invalid) {
            errors.push(syn::Error::new_spanned(
                &joint.tokens,
                format!("joint {j}: expected `revolute {{ … }}` or `prismatic {{ … }}`"),
            ));
        }
        return;
    };
    let kind = tag.unraw().to_string();
    if !JOINT_TYPES.contains(&kind.as_str()) {
        errors.push(syn::Error::new_spanned(
            tag,
            format!("unknown joint type `{kind}`: the types are {}", list(JOINT_TYPES)),
        ));
    }
    let keys = check_keys(entries, JOINT_KEYS, &format!("in joint {j}"), errors);
    let whole = &joint.tokens;
    w.field(j, "", whole, "");
    w.header("[[joint]]", whole, label(j, ""));
    let tag_value = Value { kind: Kind::Str(kind), tokens: tag.to_token_stream() };
    w.key_value("type", &tag_value, j, "type", "type");
    for (key, e) in &keys {
        if !matches!(*key, "link_name" | "mass" | "com" | "inertia") {
            w.key_value(key, &e.value, j, key, key);
        }
    }
    w.field(j, "link", whole, "");
    w.header("[joint.link]", whole, label(j, ""));
    if let Some(e) = get(&keys, "link_name") {
        w.key_value("name", &e.value, j, "link.name", "link_name");
    }
    for key in ["mass", "com"] {
        if let Some(e) = get(&keys, key) {
            w.key_value(key, &e.value, j, &format!("link.{key}"), key);
        }
    }
    if let Some(e) = get(&keys, "inertia") {
        match &e.value.kind {
            // [xx, yy, zz]: principal moments about the centre of mass.
            Kind::Array(items) if items.len() == 3 => {
                w.field(j, "link.inertia", &e.value.tokens, "inertia");
                let start = w.col;
                w.push("inertia = { about = \"com\"");
                for (name, item) in ["xx", "yy", "zz"].iter().zip(items) {
                    w.push(&format!(", {name} = "));
                    w.value(item, j, &format!("link.inertia.{name}"), "inertia");
                }
                w.push(" }");
                w.record(start, &e.value.tokens, label(j, "inertia"));
                w.push("\n");
            }
            Kind::Table(_) => w.key_value("inertia", &e.value, j, "link.inertia", "inertia"),
            _ => errors.push(syn::Error::new_spanned(
                &e.value.tokens,
                "write `inertia: [xx, yy, zz]` (principal moments about the centre of mass) or \
                 `inertia: { about: com, xx: …, yy: …, zz: …, xy: …, xz: …, yz: … }` (`about: origin` for the link \
                 frame)",
            )),
        }
    }
}

/// All the errors as one (`None` when there are none).
pub(super) fn combine(errors: Vec<syn::Error>) -> Option<syn::Error> {
    errors.into_iter().reduce(|mut all, e| {
        all.combine(e);
        all
    })
}

impl Translation {
    /// The error of the description parser, at the tokens it is about.
    fn error(&self, err: &DescriptionError) -> syn::Error {
        match err {
            DescriptionError::Syntax { line, column, message, .. } => {
                let on_line = self.recs.iter().filter(|r| r.line == *line);
                let containing = on_line.clone().filter(|r| r.start <= *column && *column < r.end.max(r.start + 1));
                let rec = containing
                    .min_by_key(|r| r.end - r.start)
                    .or_else(|| on_line.min_by_key(|r| r.start.abs_diff(*column)));
                match rec {
                    Some(r) => syn::Error::new_spanned(&r.tokens, format!("{}: {message}", r.label)),
                    None => syn::Error::new_spanned(&self.whole, message),
                }
            }
            DescriptionError::InvalidField { joint, joint_name, field, message, .. } => {
                let mut path = field.as_str();
                let rec = loop {
                    if let Some(r) = self.fields.iter().find(|r| r.joint == *joint && r.path == path) {
                        break Some(r);
                    }
                    match path.rfind('.') {
                        Some(dot) => path = &path[..dot],
                        None if !path.is_empty() => path = "",
                        None => break None,
                    }
                };
                let text = match rec {
                    Some(r) if !r.label.is_empty() => {
                        format!("joint {joint} (`{joint_name}`), `{}`: {message}", r.label)
                    }
                    _ => format!("joint {joint} (`{joint_name}`): {message}"),
                };
                let tokens = rec.map_or(&self.whole, |r| &r.tokens);
                syn::Error::new_spanned(tokens, text)
            }
            DescriptionError::InvalidRobotField { field, message, .. } => {
                let rec = self.fields.iter().find(|r| r.joint == 0 && r.path == *field);
                let tokens = rec.map_or(&self.whole, |r| &r.tokens);
                syn::Error::new_spanned(tokens, format!("`{field}`: {message}"))
            }
            other => syn::Error::new_spanned(&self.whole, other.to_string()),
        }
    }
}

/// The robot of an inline table `type_name { … }`.
pub(super) fn robot(type_name: &Ident, table: &Group) -> Result<Robot, syn::Error> {
    let translation = translate(type_name, table)?;
    let origin = format!("robot_model!({type_name})");
    Robot::from_toml_str(&translation.text, &origin).map(|(robot, _warnings)| robot).map_err(|e| translation.error(&e))
}
