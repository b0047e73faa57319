//! The robot descriptions shipped with symdyn, embedded in the binary and looked up by name.
//!
//! ```
//! let puma = robots::get("puma560").expect("built in");
//! assert!(puma.file_name.ends_with(".toml"));
//! assert!(robots::names().contains(&"scara"));
//! ```

/// One built-in description.
#[derive(Debug, Clone, Copy)]
pub struct Description {
    /// The name used on the command line.
    pub name: &'static str,
    /// The file name under `robots/descriptions/`.
    pub file_name: &'static str,
    /// What the robot is.
    pub summary: &'static str,
    /// The file's text.
    pub text: &'static str,
}

macro_rules! description {
    ($name:literal, $file:literal, $summary:literal) => {
        Description {
            name: $name,
            file_name: $file,
            summary: $summary,
            text: include_str!(concat!("../descriptions/", $file)),
        }
    };
}

/// Every built-in description.
pub const ALL: &[Description] = &[
    description!("scara", "scara.toml", "the paper's 4-DOF SCARA, joints R R T R (standard DH)"),
    description!("puma560", "puma560.toml", "PUMA 560, 6 DOF, consensus parameters (standard DH)"),
    description!(
        "puma560_3dof",
        "puma560_3dof.toml",
        "PUMA 560 first 3 joints, wrist locked at zero and lumped into link 3"
    ),
    description!("panda", "panda.toml", "7-DOF arm with the Franka Emika Panda geometry (modified DH)"),
    description!("puma560_urdf", "puma560.urdf", "PUMA 560 written as URDF (the same robot as `puma560`)"),
    description!("emps", "emps.toml", "EMPS benchmark axis: one horizontal prismatic joint with mass and friction"),
];

/// The description called `name`, if built in.
pub fn get(name: &str) -> Option<Description> {
    ALL.iter().copied().find(|d| d.name == name)
}

/// The names of all built-in descriptions.
pub fn names() -> Vec<&'static str> {
    ALL.iter().map(|d| d.name).collect()
}
