//! Reading and writing the strategy file format (TOML): the raw serde structures, their validation against the
//! model's names with line:column locations, and the writer.

use std::collections::BTreeMap;

use serde::Deserialize;
use toml::Spanned;

use super::{ALL_GROUP, Group, Location, PhaseMask, Resume, Stage, Strategy, StrategyError, stage_label};

/// A spanned name-to-value table; entries are put back in file order by their spans.
type Table<V> = BTreeMap<Spanned<String>, V>;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFile {
    #[serde(default)]
    groups: Table<Vec<Spanned<String>>>,
    #[serde(default, rename = "stage")]
    stages: Vec<RawStage>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawStage {
    name: Option<String>,
    at: Spanned<f64>,
    store: Option<Spanned<String>>,
    #[serde(default)]
    freeze: Vec<Spanned<String>>,
    #[serde(default)]
    enable: Table<Vec<Spanned<String>>>,
    #[serde(default)]
    resume: Table<Spanned<String>>,
    #[serde(default)]
    kp: Table<Spanned<f64>>,
    #[serde(default)]
    kd: Table<Spanned<f64>>,
    #[serde(default)]
    lambda: Table<Spanned<f64>>,
    #[serde(default)]
    gamma_inverse: Table<Spanned<f64>>,
    #[serde(default)]
    gamma_inverse_factor: Table<Spanned<f64>>,
}

/// The entries of a table in file order.
fn in_file_order<V>(table: &Table<V>) -> Vec<(&Spanned<String>, &V)> {
    let mut entries: Vec<_> = table.iter().collect();
    entries.sort_by_key(|(k, _)| k.span().start);
    entries
}

/// Whether `name` matches `pattern`, in which `*` stands for any run of characters.
fn glob_match(pattern: &str, name: &str) -> bool {
    let parts: Vec<&str> = pattern.split('*').collect();
    if parts.len() == 1 {
        return pattern == name;
    }
    let (first, last) = (parts[0], parts[parts.len() - 1]);
    if !name.starts_with(first) || name.len() < first.len() + last.len() || !name.ends_with(last) {
        return false;
    }
    let mut rest = &name[first.len()..name.len() - last.len()];
    for part in &parts[1..parts.len() - 1] {
        match rest.find(part) {
            Some(i) => rest = &rest[i + part.len()..],
            None => return false,
        }
    }
    true
}

struct Context<'a> {
    text: &'a str,
    parameter_names: &'a [&'a str],
    joint_names: &'a [&'a str],
}

impl Context<'_> {
    fn at<T>(&self, spanned: &Spanned<T>) -> Location {
        Location::of_offset(self.text, spanned.span().start)
    }
}

/// Parses and validates a strategy file.
pub(super) fn parse(text: &str, parameter_names: &[&str], joint_names: &[&str]) -> Result<Strategy, StrategyError> {
    let raw: RawFile = toml::from_str(text).map_err(|e| StrategyError::Syntax {
        at: Location::of_offset(text, e.span().map_or(0, |s| s.start)),
        message: e.message().trim().replace('\n', " "),
    })?;
    let cx = Context { text, parameter_names, joint_names };
    let mut strategy = Strategy::tune_all(parameter_names, joint_names);
    for (name, members) in in_file_order(&raw.groups) {
        strategy.groups.push(parse_group(&cx, name, members)?);
    }
    for (index, raw_stage) in raw.stages.iter().enumerate() {
        let stage = parse_stage(&cx, &mut strategy, index, raw_stage)?;
        strategy.stages.push(stage);
    }
    Ok(strategy)
}

fn parse_group(cx: &Context, name: &Spanned<String>, members: &[Spanned<String>]) -> Result<Group, StrategyError> {
    let group = name.get_ref().clone();
    if group == ALL_GROUP {
        return Err(StrategyError::ReservedGroupName { at: cx.at(name) });
    }
    if members.is_empty() {
        return Err(StrategyError::EmptyGroup { group, at: cx.at(name) });
    }
    let mut parameters = Vec::new();
    for member in members {
        let member_name = member.get_ref();
        if member_name == ALL_GROUP || member_name.contains('*') {
            let before = parameters.len();
            let pattern = if member_name == ALL_GROUP { "*" } else { member_name.as_str() };
            parameters
                .extend(cx.parameter_names.iter().enumerate().filter(|(_, n)| glob_match(pattern, n)).map(|(i, _)| i));
            if parameters.len() == before {
                return Err(StrategyError::PatternMatchesNothing {
                    pattern: member_name.clone(),
                    group,
                    at: cx.at(member),
                });
            }
        } else {
            match cx.parameter_names.iter().position(|n| n == member_name) {
                Some(i) => parameters.push(i),
                None => {
                    return Err(StrategyError::UnknownParameter {
                        name: member_name.clone(),
                        group,
                        at: cx.at(member),
                    });
                }
            }
        }
    }
    parameters.sort_unstable();
    parameters.dedup();
    Ok(Group { name: group, parameters })
}

fn parse_stage(cx: &Context, strategy: &mut Strategy, index: usize, raw: &RawStage) -> Result<Stage, StrategyError> {
    let label = stage_label(index, raw.name.as_deref());
    let at = *raw.at.get_ref();
    if !at.is_finite() || at < 0.0 {
        return Err(StrategyError::BadTime {
            stage: label,
            value: at,
            reason: "times must be finite and non-negative".to_string(),
            at: cx.at(&raw.at),
        });
    }
    if let Some(previous) = strategy.stages.last()
        && at < previous.at
    {
        return Err(StrategyError::BadTime {
            stage: label,
            value: at,
            reason: format!("stages must be in time order (the previous one is at t = {} s)", previous.at),
            at: cx.at(&raw.at),
        });
    }
    let group_of = |strategy: &Strategy, name: &Spanned<String>| {
        strategy.group_index(name.get_ref()).ok_or_else(|| StrategyError::UnknownGroup {
            name: name.get_ref().clone(),
            stage: label.clone(),
            at: cx.at(name),
        })
    };
    let mut stage = Stage { name: raw.name.clone(), at, ..Stage::default() };

    if let Some(store) = &raw.store {
        let name = store.get_ref();
        let reason = if name == "current" || name == "initial" {
            Some("reserved")
        } else if strategy.store_names.contains(name) {
            Some("already used by an earlier stage")
        } else {
            None
        };
        if let Some(reason) = reason {
            return Err(StrategyError::BadStoreName { name: name.clone(), reason, stage: label, at: cx.at(store) });
        }
        strategy.store_names.push(name.clone());
        stage.store = Some(strategy.store_names.len() - 1);
    }
    for name in &raw.freeze {
        stage.freeze.push(group_of(strategy, name)?);
    }
    for (name, phases) in in_file_order(&raw.enable) {
        let group = group_of(strategy, name)?;
        let mut mask = PhaseMask::NONE;
        for phase in phases {
            mask = mask.union(PhaseMask::parse(phase.get_ref()).ok_or_else(|| StrategyError::BadPhase {
                phase: phase.get_ref().clone(),
                group: name.get_ref().clone(),
                stage: label.clone(),
                at: cx.at(phase),
            })?);
        }
        if stage.freeze.contains(&group) {
            return Err(StrategyError::FrozenAndEnabled {
                group: name.get_ref().clone(),
                stage: label,
                at: cx.at(name),
            });
        }
        stage.enable.push((group, mask));
    }
    let changes = raw.store.is_some()
        || !raw.freeze.is_empty()
        || !raw.enable.is_empty()
        || !raw.resume.is_empty()
        || [&raw.kp, &raw.kd, &raw.lambda, &raw.gamma_inverse, &raw.gamma_inverse_factor].iter().any(|t| !t.is_empty());
    if !changes {
        return Err(StrategyError::EmptyStage { stage: label, at: cx.at(&raw.at) });
    }
    for (name, from) in in_file_order(&raw.resume) {
        let group = group_of(strategy, name)?;
        let resume = match from.get_ref().as_str() {
            "current" => Resume::Current,
            "initial" => Resume::Initial,
            other => match strategy.store_names.iter().position(|s| s == other) {
                Some(k) => Resume::Stored(k),
                None => {
                    return Err(StrategyError::UnknownStore {
                        name: other.to_string(),
                        group: name.get_ref().clone(),
                        stage: label,
                        at: cx.at(from),
                    });
                }
            },
        };
        stage.resume.push((group, resume));
    }
    for (gain, table, target) in
        [("kp", &raw.kp, &mut stage.kp), ("kd", &raw.kd, &mut stage.kd), ("lambda", &raw.lambda, &mut stage.lambda)]
    {
        for (name, value) in in_file_order(table) {
            let joint =
                cx.joint_names.iter().position(|j| j == name.get_ref()).ok_or_else(|| StrategyError::UnknownJoint {
                    name: name.get_ref().clone(),
                    gain,
                    stage: label.clone(),
                    at: cx.at(name),
                })?;
            target.push((joint, positive(gain, name, value, &label, cx)?));
        }
    }
    for (gain, table, target) in [
        ("gamma_inverse", &raw.gamma_inverse, &mut stage.gamma_inverse),
        ("gamma_inverse_factor", &raw.gamma_inverse_factor, &mut stage.gamma_inverse_factor),
    ] {
        // Group entries first, then single parameters, so that the more specific entry wins.
        // A parameter set twice keeps the later value (the entries are assignments), at its first position.
        let mut by_parameter = Vec::new();
        for (name, value) in in_file_order(table) {
            let v = positive(gain, name, value, &label, cx)?;
            if let Some(group) = strategy.group_index(name.get_ref()) {
                for &p in &strategy.groups[group].parameters {
                    assign(target, p, v);
                }
            } else if let Some(p) = cx.parameter_names.iter().position(|n| n == name.get_ref()) {
                by_parameter.push((p, v));
            } else {
                return Err(StrategyError::UnknownGammaTarget {
                    name: name.get_ref().clone(),
                    gain,
                    stage: label,
                    at: cx.at(name),
                });
            }
        }
        for (p, v) in by_parameter {
            assign(target, p, v);
        }
    }
    Ok(stage)
}

/// Sets the entry of parameter `p` in an assignment list, or appends one.
fn assign(entries: &mut Vec<(usize, f64)>, p: usize, v: f64) {
    match entries.iter_mut().find(|(q, _)| *q == p) {
        Some(entry) => entry.1 = v,
        None => entries.push((p, v)),
    }
}

fn positive(
    gain: &'static str,
    name: &Spanned<String>,
    value: &Spanned<f64>,
    label: &str,
    cx: &Context,
) -> Result<f64, StrategyError> {
    let v = *value.get_ref();
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(StrategyError::BadValue {
            gain,
            name: name.get_ref().clone(),
            value: v,
            stage: label.to_string(),
            at: cx.at(value),
        })
    }
}

/// A TOML string literal.
fn quoted(s: &str) -> String {
    toml::Value::String(s.to_string()).to_string()
}

/// A TOML float literal that reads back to the same value.
fn float(v: f64) -> String {
    let text = format!("{v:?}");
    if text.contains(['.', 'e', 'E', 'i', 'n']) { text } else { format!("{text}.0") }
}

/// Writes a strategy in the file format.
pub(super) fn write(strategy: &Strategy) -> String {
    use std::fmt::Write as _;
    let mut out = String::new();
    let list = |items: Vec<String>| format!("[{}]", items.join(", "));
    let table = |items: Vec<String>| format!("{{ {} }}", items.join(", "));
    if strategy.groups.len() > 1 {
        out.push_str("[groups]\n");
        for group in &strategy.groups[1..] {
            let members = group.parameters.iter().map(|&p| quoted(&strategy.parameter_names[p])).collect();
            let _ = writeln!(out, "{} = {}", quoted(&group.name), list(members));
        }
    }
    for stage in &strategy.stages {
        out.push_str("\n[[stage]]\n");
        if let Some(name) = &stage.name {
            let _ = writeln!(out, "name = {}", quoted(name));
        }
        let _ = writeln!(out, "at = {}", float(stage.at));
        if let Some(store) = stage.store {
            let _ = writeln!(out, "store = {}", quoted(&strategy.store_names[store]));
        }
        let group_name = |g: usize| quoted(&strategy.groups[g].name);
        if !stage.freeze.is_empty() {
            let _ = writeln!(out, "freeze = {}", list(stage.freeze.iter().map(|&g| group_name(g)).collect()));
        }
        if !stage.enable.is_empty() {
            let items = stage
                .enable
                .iter()
                .map(|&(g, mask)| {
                    let phases = mask.phases().map(|p| quoted(p.key())).collect();
                    format!("{} = {}", group_name(g), list(phases))
                })
                .collect();
            let _ = writeln!(out, "enable = {}", table(items));
        }
        if !stage.resume.is_empty() {
            let items = stage
                .resume
                .iter()
                .map(|&(g, r)| {
                    let from = match r {
                        Resume::Current => "current",
                        Resume::Initial => "initial",
                        Resume::Stored(k) => strategy.store_names[k].as_str(),
                    };
                    format!("{} = {}", group_name(g), quoted(from))
                })
                .collect();
            let _ = writeln!(out, "resume = {}", table(items));
        }
        for (key, entries) in [("kp", &stage.kp), ("kd", &stage.kd), ("lambda", &stage.lambda)] {
            if !entries.is_empty() {
                let items = entries
                    .iter()
                    .map(|&(j, v)| format!("{} = {}", quoted(&strategy.joint_names[j]), float(v)))
                    .collect();
                let _ = writeln!(out, "{key} = {}", table(items));
            }
        }
        for (key, entries) in
            [("gamma_inverse", &stage.gamma_inverse), ("gamma_inverse_factor", &stage.gamma_inverse_factor)]
        {
            if !entries.is_empty() {
                let items = entries
                    .iter()
                    .map(|&(p, v)| format!("{} = {}", quoted(&strategy.parameter_names[p]), float(v)))
                    .collect();
                let _ = writeln!(out, "{key} = {}", table(items));
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::glob_match;

    #[test]
    fn glob_patterns() {
        for (pattern, name, want) in [
            ("FV*", "FV1", true),
            ("FV*", "FC1", false),
            ("*4", "MX4", true),
            ("*4", "MX3", false),
            ("M*R*", "MXR2", true),
            ("*", "ZZR1", true),
            ("ZZ4", "ZZ4", true),
            ("ZZ4", "ZZ41", false),
            ("a*a", "a", false),
        ] {
            assert_eq!(glob_match(pattern, name), want, "glob_match({pattern:?}, {name:?})");
        }
    }
}
