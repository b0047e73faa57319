//! Arguments shared by the commands: which robot to load (with the URDF import options), and comma-separated number
//! lists.

use std::collections::BTreeMap;

use anyhow::{Result, bail};
use symdyn::robot::Robot;
use symdyn::robot::urdf::{OffChain, UrdfOptions};

/// The robot a command works on, with the URDF chain options.
#[derive(Debug, Clone, Default, clap::Args)]
pub struct RobotArgs {
    /// A built-in robot name (see `symdyn list`) or a path to a .toml or .urdf description.
    #[arg(value_name = "ROBOT")]
    pub robot: String,
    /// URDF only: the link the chain starts from (default: the root link).
    #[arg(long, value_name = "LINK")]
    pub base: Option<String>,
    /// URDF only: the link the chain ends at (default: the only leaf link).
    #[arg(long, value_name = "LINK")]
    pub tip: Option<String>,
    /// URDF only: what to do with movable joints off the chain (a gripper's fingers) [default: lock, each at 0
    /// clamped into its limits unless --lock gives its position].
    #[arg(long, value_enum, value_name = "MODE")]
    pub off_chain: Option<OffChainMode>,
    /// URDF only: the positions (rad or m) to lock off-chain joints at, e.g. `--lock finger1=0.02,finger2=0.02`;
    /// a position outside the joint's limits is clamped into them. May be repeated. [default: 0 clamped into the
    /// limits]
    #[arg(long, value_name = "JOINT=VALUE[,JOINT=VALUE...]", allow_hyphen_values = true)]
    pub lock: Vec<String>,
}

/// The treatment of movable joints off the URDF chain (`--off-chain`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum OffChainMode {
    /// Lock each joint and merge the links behind it into the chain link it hangs from.
    Lock,
    /// Leave the joint and every link behind it out of the model.
    Drop,
}

impl RobotArgs {
    /// Loads the robot, printing each warning of the description to stderr as one `warning: …` line.
    pub fn load(&self) -> Result<Robot> {
        let options = self.urdf_options()?;
        // The description's error names the file (or the name asked for) already: no context that repeats it.
        let (robot, warnings) = Robot::load_with(&self.robot, &options).map_err(anyhow::Error::new)?;
        for warning in &warnings {
            // `Warning`'s Display already starts with `warning: ` and names the file.
            crate::note!("{}", single_line(&warning.to_string()));
        }
        Ok(robot)
    }

    /// The URDF import options of the command line, after checking that they fit the description and each other.
    pub fn urdf_options(&self) -> Result<UrdfOptions> {
        let given: Vec<&str> = [
            (self.base.is_some(), "--base"),
            (self.tip.is_some(), "--tip"),
            (self.off_chain.is_some(), "--off-chain"),
            (!self.lock.is_empty(), "--lock"),
        ]
        .into_iter()
        .filter_map(|(on, flag)| on.then_some(flag))
        .collect();
        if !given.is_empty() && !Robot::is_urdf_spec(&self.robot) {
            let verb = if given.len() == 1 { "applies" } else { "apply" };
            bail!("{} {verb} to URDF descriptions only, and `{}` is not one", join_and(&given), self.robot);
        }
        let lock_positions = parse_lock_positions(&self.lock)?;
        let off_chain = match self.off_chain {
            None | Some(OffChainMode::Lock) => OffChain::Lock,
            Some(OffChainMode::Drop) => OffChain::Drop,
        };
        if off_chain == OffChain::Drop && !lock_positions.is_empty() {
            bail!("--lock positions locked joints, and --off-chain drop leaves the joints off the chain out");
        }
        Ok(UrdfOptions { base: self.base.clone(), tip: self.tip.clone(), off_chain, lock_positions })
    }
}

/// The default of `--max-joints` for `gen`, `params`, `graph` and `eval --generated`, whose derivations grow with
/// about the fourth power of the number of joints (measured on general chains in a debug build on 2 busy cores: 6 s
/// at 10 joints, 1–2 min at 20; a release build is about 10 times faster).
pub const DEFAULT_MAX_JOINTS: usize = 40;

/// The default of `--max-joints` for `eval`, whose recursions are cheaper (0.1 s at 10 joints, 15 s at 40 in a debug
/// build).
pub const DEFAULT_MAX_JOINTS_EVAL: usize = 100;

/// Refuses a robot with more than `limit` joints before `what` (a noun phrase: "the base parameters") is computed,
/// and says on standard error that a long chain takes a while.
///
/// The error names the robot, its size, the limit and the option that raises it.
pub fn check_chain_length(robot: &Robot, limit: usize, what: &str) -> Result<()> {
    let n = robot.dof();
    if n > limit {
        bail!(
            "`{}` has {n} joints, more than --max-joints {limit}: computing {what} of a chain this long would take very long \
             (the time grows with about the fourth power of the number of joints); --max-joints {n} raises the limit",
            robot.name
        );
    }
    if n > 20 {
        crate::note!("note: `{}` has {n} joints: computing {what} of a chain this long takes minutes", robot.name);
    }
    Ok(())
}

/// `a`, `a and b`, `a, b and c`.
fn join_and(items: &[&str]) -> String {
    match items {
        [rest @ .., last] if !rest.is_empty() => format!("{} and {last}", rest.join(", ")),
        _ => items.join(""),
    }
}

/// Parses the `--lock` values: comma-separated `JOINT=VALUE` entries (whitespace around them allowed), each joint at
/// most once over all of them.
///
/// Errors name the entry: "--lock: `j1=abc`: `abc` is not a number".
pub fn parse_lock_positions(values: &[String]) -> Result<BTreeMap<String, f64>> {
    let mut positions = BTreeMap::new();
    for text in values {
        if text.trim().is_empty() {
            bail!("--lock is empty: give JOINT=VALUE entries, comma-separated");
        }
        for entry in text.split(',').map(str::trim) {
            let Some((joint, value)) = entry.split_once('=') else {
                bail!("--lock: `{entry}` is not JOINT=VALUE");
            };
            let (joint, value) = (joint.trim(), value.trim());
            if joint.is_empty() {
                bail!("--lock: `{entry}` has no joint name before `=`");
            }
            if value.is_empty() {
                bail!("--lock: `{entry}` has no position after `=`");
            }
            let position: f64 =
                value.parse().map_err(|_| anyhow::anyhow!("--lock: `{entry}`: `{value}` is not a number"))?;
            if !position.is_finite() {
                bail!("--lock: `{entry}`: `{value}` is not a finite number");
            }
            if positions.insert(joint.to_string(), position).is_some() {
                bail!("--lock: `{entry}`: joint `{joint}` is given twice");
            }
        }
    }
    Ok(positions)
}

/// Joins the lines of a message so that every warning takes exactly one line of stderr.
fn single_line(message: &str) -> String {
    message.lines().map(str::trim).filter(|l| !l.is_empty()).collect::<Vec<_>>().join(" ")
}

/// Parses the comma-separated numbers given to option `flag` (e.g. `--q`); whitespace around entries is allowed.
///
/// Errors name the option and the 1-based entry: "--q: `x` is not a number (entry 2)".
pub fn parse_list(flag: &str, text: &str) -> Result<Vec<f64>> {
    if text.trim().is_empty() {
        bail!("{flag} is empty: give comma-separated numbers");
    }
    text.split(',')
        .enumerate()
        .map(|(i, entry)| {
            let entry = entry.trim();
            let value: f64 =
                entry.parse().map_err(|_| anyhow::anyhow!("{flag}: `{entry}` is not a number (entry {})", i + 1))?;
            if !value.is_finite() {
                bail!("{flag}: `{entry}` is not a finite number (entry {})", i + 1);
            }
            Ok(value)
        })
        .collect()
}

/// Parses option `flag` and checks that it has one value per joint of `robot`:
/// "--q has 2 values, puma560 has 6 joints".
pub fn joint_vector(flag: &str, text: &str, robot: &Robot) -> Result<Vec<f64>> {
    if text.trim().is_empty() {
        bail!("{flag} is empty: give one comma-separated number per joint ({} has {})", robot.name, robot.dof());
    }
    let values = parse_list(flag, text)?;
    if values.len() != robot.dof() {
        let plural = |n: usize, word: &str| format!("{n} {word}{}", if n == 1 { "" } else { "s" });
        bail!("{flag} has {}, {} has {}", plural(values.len(), "value"), robot.name, plural(robot.dof(), "joint"));
    }
    Ok(values)
}

#[cfg(test)]
mod tests {
    use super::{parse_list, parse_lock_positions};

    #[test]
    fn parses_negative_and_spaced_entries() {
        let v = parse_list("--q", "-0.1, 0.2,3e-1").expect("valid list");
        assert_eq!(v, vec![-0.1, 0.2, 0.3]);
    }

    #[test]
    fn names_the_bad_entry() {
        let e = parse_list("--q", "1,x,3").expect_err("x is not a number");
        assert_eq!(e.to_string(), "--q: `x` is not a number (entry 2)");
        let e = parse_list("--qd", "1,,3").expect_err("empty entry");
        assert_eq!(e.to_string(), "--qd: `` is not a number (entry 2)");
        let e = parse_list("--qdd", "1,inf").expect_err("not finite");
        assert_eq!(e.to_string(), "--qdd: `inf` is not a finite number (entry 2)");
    }

    #[test]
    fn parses_lock_positions_over_repeated_options() {
        let values = ["finger1=0.02, finger2 = -1e-3".to_string(), "wrist=1".to_string()];
        let positions = parse_lock_positions(&values).expect("valid entries");
        let got: Vec<(&str, f64)> = positions.iter().map(|(k, v)| (k.as_str(), *v)).collect();
        assert_eq!(got, [("finger1", 0.02), ("finger2", -1e-3), ("wrist", 1.0)]);
    }

    #[test]
    fn names_the_bad_lock_entry() {
        let error = |text: &str| parse_lock_positions(&[text.to_string()]).expect_err(text).to_string();
        assert_eq!(error("j1"), "--lock: `j1` is not JOINT=VALUE");
        assert_eq!(error("j1="), "--lock: `j1=` has no position after `=`");
        assert_eq!(error("=0.3"), "--lock: `=0.3` has no joint name before `=`");
        assert_eq!(error("j1=abc"), "--lock: `j1=abc`: `abc` is not a number");
        assert_eq!(error("j1=nan"), "--lock: `j1=nan`: `nan` is not a finite number");
        assert_eq!(error("j1=0.1,j2=0,j1=0.2"), "--lock: `j1=0.2`: joint `j1` is given twice");
        assert_eq!(error(" "), "--lock is empty: give JOINT=VALUE entries, comma-separated");
    }
}
