//! The compiled models of the built-in robots (the `generated` crate), looked up by name for the commands that run a
//! model in a loop (`converge`, `identify`): one generic function serves every robot through [`ModelVisitor`].

use anyhow::{Result, bail};
use symdyn_model::RobotModel;

/// Something to do with a compiled model of any size; [`visit`] calls it with the model a name stands for.
pub trait ModelVisitor {
    /// What the visit gives.
    type Output;
    /// Runs on `model`.
    fn visit<M, const N: usize, const B: usize>(self, model: M) -> Result<Self::Output>
    where
        M: RobotModel<N, B> + Clone + Send + 'static;
}

/// The names of the robots with a compiled model.
pub const COMPILED: [&str; 6] = ["scara", "puma560_3dof", "puma560", "panda", "puma560_urdf", "emps"];

/// Calls `visitor` with the compiled model of the built-in robot `name`; any other name is an error that lists the
/// robots with a compiled model.
pub fn visit<V: ModelVisitor>(name: &str, visitor: V) -> Result<V::Output> {
    match name {
        "scara" => visitor.visit(generated::Scara),
        "puma560_3dof" => visitor.visit(generated::Puma5603Dof),
        "puma560" => visitor.visit(generated::Puma560),
        "panda" => visitor.visit(generated::Panda),
        "puma560_urdf" => visitor.visit(generated::Puma560Urdf),
        "emps" => visitor.visit(generated::Emps),
        other => {
            let why = if robots::get(other).is_some() {
                "is a built-in description without a compiled model"
            } else if std::path::Path::new(other).exists() {
                "is a description file; this command runs a compiled model (generate one with `symdyn gen` or \
                 `robot_model!` and call the symdyn-sim / symdyn-ident libraries)"
            } else {
                "is not a built-in robot"
            };
            bail!("robot `{other}` {why}; the robots with a compiled model are {}", COMPILED.join(", "))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Name;
    impl ModelVisitor for Name {
        type Output = &'static str;
        fn visit<M, const N: usize, const B: usize>(self, model: M) -> Result<&'static str>
        where
            M: RobotModel<N, B> + Clone + Send + 'static,
        {
            Ok(model.name())
        }
    }

    #[test]
    fn every_compiled_model_is_found_under_its_builtin_name() {
        for name in COMPILED {
            let got = visit(name, Name).unwrap();
            // The URDF PUMA's description calls the robot `puma560`.
            let want = if name == "puma560_urdf" { "puma560" } else { name };
            assert_eq!(got, want);
            assert!(robots::get(name).is_some(), "{name} is not a built-in description");
        }
        let err = visit("kuka", Name).unwrap_err().to_string();
        assert!(err.contains("robot `kuka` is not a built-in robot") && err.contains("scara"), "{err}");
    }
}
