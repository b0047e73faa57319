//! The compiled models of the built-in robots (the `generated` crate), looked up by name for the commands that run a
//! model in a loop (`converge`, `identify`): one generic function serves every robot through [`ModelVisitor`], and
//! the robots are those of the registry (`robots::ALL`) with a compiled model, through `generated::for_each_model!`.

use anyhow::Result;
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

/// The names of the robots with a compiled model, comma-separated, in the registry's order (for help texts and
/// errors).
pub fn compiled_list() -> String {
    generated::MODELS.join(", ")
}

/// Calls `visitor` with the compiled model of the built-in robot `name`; any other name is an error that lists the
/// robots with a compiled model.
pub fn visit<V: ModelVisitor>(name: &str, visitor: V) -> Result<V::Output> {
    macro_rules! dispatch {
        ($($module:ident => $model:ident),* $(,)?) => {
            match name {
                $(stringify!($module) => visitor.visit(generated::$model),)*
                other => Err(unknown(other)),
            }
        };
    }
    generated::for_each_model!(dispatch)
}

/// The error for `name`, a robot without a compiled model: why, and which robots have one.
fn unknown(name: &str) -> anyhow::Error {
    let why = if robots::get(name).is_some() {
        "is a built-in description without a compiled model"
    } else if std::path::Path::new(name).exists() {
        "is a description file; this command runs a compiled model (generate one with `symdyn gen` or \
         `robot_model!` and call the symdyn-sim / symdyn-ident libraries)"
    } else {
        "is not a built-in robot"
    };
    anyhow::anyhow!("robot `{name}` {why}; the robots with a compiled model are {}", compiled_list())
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
    fn every_registry_robot_with_a_compiled_model_is_found_under_its_name() {
        assert_eq!(generated::MODELS, robots::compiled_names().as_slice());
        for d in robots::compiled() {
            let got = visit(d.name, Name).unwrap();
            // The robot's name in its description; the URDF PUMA's calls it `puma560`.
            let (robot, _) = symdyn::robot::Robot::load(d.name, None, None).expect("built in");
            assert_eq!(got, robot.name, "{}", d.name);
        }
        let err = visit("kuka", Name).unwrap_err().to_string();
        let want =
            format!("robot `kuka` is not a built-in robot; the robots with a compiled model are {}", compiled_list());
        assert_eq!(err, want);
        assert!(compiled_list().contains("scara"), "{err}");
    }
}
