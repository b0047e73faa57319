//! The robot descriptions shipped with symdyn, embedded in the binary and looked up by name: the one registry of the
//! built-in robots, which also says which of them have a compiled model in the `generated` crate (and its type).
//!
//! ```
//! let puma = robots::get("puma560").expect("built in");
//! assert!(puma.file_name.ends_with(".toml"));
//! assert_eq!(puma.model, Some("Puma560"));
//! assert!(robots::names().contains(&"scara"));
//! assert!(robots::compiled_names().contains(&"puma560_3dof"));
//! ```
//!
//! # Adding a robot
//!
//! Put its description into `descriptions/`, add a line to [`ALL`] (with `model = "TypeName"` for a compiled model),
//! and run `generated/regenerate`: it writes `generated/src/<name>.rs` and the crate's module list, so every command
//! that runs a compiled model (`symdyn converge`, `symdyn identify`) knows the robot.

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
    /// The Rust type of its compiled model in the `generated` crate (`generated::Scara`), if it has one; the module
    /// is the robot's name (`generated::scara`).
    pub model: Option<&'static str>,
}

macro_rules! description {
    ($name:literal, $file:literal, $summary:literal $(, model = $model:literal)? $(,)?) => {
        Description {
            name: $name,
            file_name: $file,
            summary: $summary,
            text: include_str!(concat!("../descriptions/", $file)),
            model: description!(@model $($model)?),
        }
    };
    (@model $model:literal) => {
        Some($model)
    };
    (@model) => {
        None
    };
}

/// Every built-in description, in the order `symdyn list` shows them (and the compiled models are listed).
pub const ALL: &[Description] = &[
    description!("scara", "scara.toml", "the paper's 4-DOF SCARA, joints R R T R (standard DH)", model = "Scara"),
    description!("puma560", "puma560.toml", "PUMA 560, 6 DOF, consensus parameters (standard DH)", model = "Puma560"),
    description!(
        "puma560_3dof",
        "puma560_3dof.toml",
        "PUMA 560 first 3 joints, wrist locked at zero and lumped into link 3",
        model = "Puma5603Dof"
    ),
    description!(
        "panda",
        "panda.toml",
        "7-DOF arm with the Franka Emika Panda geometry (modified DH)",
        model = "Panda"
    ),
    description!(
        "puma560_urdf",
        "puma560.urdf",
        "PUMA 560 written as URDF (the same robot as `puma560`)",
        model = "Puma560Urdf"
    ),
    description!(
        "emps",
        "emps.toml",
        "EMPS benchmark axis: one horizontal prismatic joint with mass and friction",
        model = "Emps"
    ),
];

/// The description called `name`, if built in.
pub fn get(name: &str) -> Option<Description> {
    ALL.iter().copied().find(|d| d.name == name)
}

/// The names of all built-in descriptions.
pub fn names() -> Vec<&'static str> {
    ALL.iter().map(|d| d.name).collect()
}

/// The built-in descriptions with a compiled model in the `generated` crate, in the order of [`ALL`].
pub fn compiled() -> impl Iterator<Item = &'static Description> {
    ALL.iter().filter(|d| d.model.is_some())
}

/// The names of the built-in robots with a compiled model, in the order of [`ALL`].
pub fn compiled_names() -> Vec<&'static str> {
    compiled().map(|d| d.name).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique_module_names_and_model_types_unique_type_names() {
        let mut seen = std::collections::BTreeSet::new();
        for d in ALL {
            assert!(seen.insert(d.name), "{} is registered twice", d.name);
            let module = d.name.chars().next().is_some_and(|c| c.is_ascii_lowercase())
                && d.name.chars().all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_');
            assert!(module, "{}: a name is the module of its compiled model: lower case, digits and _", d.name);
        }
        let mut types = std::collections::BTreeSet::new();
        for (name, ty) in compiled().map(|d| (d.name, d.model.unwrap_or_default())) {
            assert!(types.insert(ty), "{name}: the type {ty} is another robot's");
            let camel = ty.chars().next().is_some_and(|c| c.is_ascii_uppercase())
                && ty.chars().all(|c| c.is_ascii_alphanumeric());
            assert!(camel, "{name}: the model type `{ty}` is not a CamelCase Rust type name");
        }
    }
}
