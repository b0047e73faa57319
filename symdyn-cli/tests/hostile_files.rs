//! Hostile inputs about files and streams, over every command: outputs onto inputs, outputs into missing
//! directories, missing and unreadable inputs, standard output and standard error that cannot be written, and the
//! usage errors of the argument parser (exit code 2).

mod hostile;
use hostile::{Case, TWO_LINK, run_all};

/// A measured run of the EMPS axis in the columns `symdyn identify` reads (time, position, force).
fn emps_csv(rows: usize) -> String {
    let mut text = String::from("t,q1,tau1\n");
    for k in 0..rows {
        let t = k as f64 * 1e-3;
        let w = 2.0 * std::f64::consts::PI;
        let (x, v, a) = (0.1 * (w * t).sin(), 0.1 * w * (w * t).cos(), -0.1 * w * w * (w * t).sin());
        let force = 5.0 * a + 200.0 * v + 20.0 * v.signum() - 3.0;
        text.push_str(&format!("{t},{x},{force}\n"));
    }
    text
}

/// A joint's input/output record in the columns `symdyn ident` reads by default.
fn arx_csv(rows: usize) -> String {
    let mut text = String::from("t,u,y\n");
    let (mut y1, mut u1) = (0.0, 0.0);
    for k in 0..rows {
        let u = if (k / 50) % 2 == 0 { 1.0 } else { -1.0 };
        let y = 0.9 * y1 + 0.1 * u1;
        text.push_str(&format!("{},{u},{y}\n", k as f64 * 1e-3));
        (y1, u1) = (y, u);
    }
    text
}

fn outputs_onto_inputs() -> Vec<Case> {
    vec![
        Case::new("gen: the output is the description")
            .file("r.toml", TWO_LINK)
            .args(&["gen", "{dir}/r.toml", "-o", "{dir}/r.toml"])
            .fails(&["--output", "r.toml", "destroy the input"]),
        Case::new("gen: the output is the description, spelled another way")
            .file("r.toml", TWO_LINK)
            .args(&["gen", "{dir}/r.toml", "-o", "{dir}/./r.toml"])
            .fails(&["--output", "destroy the input"]),
        Case::new("gen: the output in a missing directory")
            .args(&["gen", "scara", "-o", "{dir}/no/such/dir/scara.rs"])
            .fails(&["--output", "does not exist"]),
        // A device as the output: written in place (a rename over it would replace the device node), and a
        // write that fails is an error.
        Case::new("gen: the output is /dev/full").args(&["gen", "scara", "-o", "/dev/full"]).fails(&["/dev/full"]),
        Case::new("gen: the output is /dev/null")
            .args(&["gen", "scara", "-o", "/dev/null"])
            .succeeds(&[])
            .forbid("error"),
        Case::new("gen: the output is a directory").args(&["gen", "scara", "-o", "{dir}"]).fails(&["is a directory"]),
        Case::new("gen: --stats with -o writes the file and prints the counts")
            .args(&["gen", "scara", "--stats", "-o", "{dir}/scara.rs"])
            .succeeds(&["inverse_dynamics"]),
        Case::new("converge: the log is the strategy")
            .file("s.toml", "[[stage]]\n")
            .args(&["converge", "scara", "--strategy", "{dir}/s.toml", "--log", "{dir}/s.toml", "--duration", "0.1"])
            .fails(&["--log", "destroy the input"]),
        Case::new("converge: the log in a missing directory")
            .args(&["converge", "scara", "--log", "{dir}/missing/log.csv", "--duration", "0.1"])
            .fails(&["--log", "does not exist"])
            .within(20),
        Case::new("converge: the log is a directory")
            .args(&["converge", "scara", "--log", "{dir}", "--duration", "0.1"])
            .fails(&["--log", "is a directory"])
            .within(20),
        Case::new("converge --multistep: the logs in a missing directory")
            .args(&["converge", "puma560", "--multistep", "--log", "{dir}/missing/log.csv", "--duration", "0.1"])
            .fails(&["--log", "does not exist"])
            .within(20),
        Case::new("identify: the plot is the data")
            .file("d.png", emps_csv(200))
            .args(&["identify", "emps", "--data", "{dir}/d.png", "--plot", "{dir}/d.png"])
            .fails(&["--plot", "destroy the input"]),
        Case::new("identify: the plot is the validation data")
            .file("d.csv", emps_csv(200))
            .file("v.svg", emps_csv(200))
            .args(&["identify", "emps", "--data", "{dir}/d.csv", "--validate", "{dir}/v.svg", "--plot", "{dir}/v.svg"])
            .fails(&["--plot", "destroy the input"]),
        Case::new("identify: the plot in a missing directory, refused before the work")
            .file("d.csv", emps_csv(200))
            .args(&["identify", "emps", "--data", "{dir}/d.csv", "--plot", "{dir}/missing/fit.png"])
            .fails(&["--plot", "does not exist"])
            .within(10),
        Case::new("identify: a plot that is neither PNG nor SVG")
            .file("d.csv", emps_csv(200))
            .args(&["identify", "emps", "--data", "{dir}/d.csv", "--plot", "{dir}/fit.jpg"])
            .fails(&["--plot", ".png or .svg"]),
        Case::new("ident: the plot is the data")
            .file("d.png", arx_csv(400))
            .args(&["ident", "{dir}/d.png", "--input", "u", "--output", "y", "--ts", "0.001", "--plot", "{dir}/d.png"])
            .fails(&["--plot", "destroy the input"]),
        Case::new("ident: the plot in a missing directory, refused before the work")
            .file("d.csv", arx_csv(400))
            .args(&[
                "ident",
                "{dir}/d.csv",
                "--input",
                "u",
                "--output",
                "y",
                "--ts",
                "0.001",
                "--plot",
                "{dir}/missing/fit.svg",
            ])
            .fails(&["--plot", "does not exist"])
            .within(10),
        Case::new("ident: the plot is the validation data")
            .file("d.csv", arx_csv(400))
            .file("v.png", arx_csv(400))
            .args(&[
                "ident",
                "{dir}/d.csv",
                "--input",
                "u",
                "--output",
                "y",
                "--ts",
                "0.001",
                "--validate",
                "{dir}/v.png",
                "--plot",
                "{dir}/v.png",
            ])
            .fails(&["--plot", "destroy the input"]),
    ]
}

fn missing_and_unreadable_inputs() -> Vec<Case> {
    vec![
        Case::new("inspect: a description that does not exist")
            .args(&["inspect", "{dir}/none.toml"])
            .fails(&["none.toml"]),
        Case::new("eval: a URDF that does not exist")
            .args(&["eval", "{dir}/none.urdf", "--q", "0", "--qd", "0", "--qdd", "0"])
            .fails(&["none.urdf"]),
        Case::new("gen: a directory as the description").args(&["gen", "{dir}"]).fails(&["{dir}"]),
        Case::new("params: an empty description")
            .file("e.toml", "")
            .args(&["params", "{dir}/e.toml"])
            .fails(&["e.toml"]),
        Case::new("graph: binary garbage as a description")
            .file("g.toml", [0u8, 159, 146, 150, 255, 0, 1, 2])
            .args(&["graph", "{dir}/g.toml"])
            .fails(&["g.toml"]),
        Case::new("inspect: a description without an extension is read by its content")
            .file("robot", TWO_LINK)
            .args(&["inspect", "{dir}/robot"])
            .succeeds(&["two_link"]),
        Case::new("inspect: an unknown built-in name").args(&["inspect", "kuka_kr6"]).fails(&["kuka_kr6"]),
        Case::new("identify: data that does not exist")
            .args(&["identify", "emps", "--data", "{dir}/none.csv"])
            .fails(&["none.csv"]),
        Case::new("identify: validation data that does not exist")
            .file("d.csv", emps_csv(200))
            .args(&["identify", "emps", "--data", "{dir}/d.csv", "--validate", "{dir}/none.csv"])
            .fails(&["none.csv"]),
        Case::new("identify: a robot without a compiled model")
            .file("d.csv", emps_csv(200))
            .file("r.toml", TWO_LINK)
            .args(&["identify", "{dir}/r.toml", "--data", "{dir}/d.csv"])
            .fails(&["r.toml", "compiled model"]),
        Case::new("ident: data that does not exist")
            .args(&["ident", "{dir}/none.csv", "--input", "u", "--output", "y", "--ts", "0.001"])
            .fails(&["none.csv"]),
        Case::new("ident: a directory as the data")
            .args(&["ident", "{dir}", "--input", "u", "--output", "y", "--ts", "0.001"])
            .fails(&["{dir}"]),
        Case::new("converge: a strategy that does not exist")
            .args(&["converge", "scara", "--strategy", "{dir}/none.toml", "--duration", "0.1"])
            .fails(&["--strategy", "none.toml"]),
        Case::new("converge: an unknown robot").args(&["converge", "kuka", "--duration", "0.1"]).fails(&["kuka"]),
    ]
}

fn streams() -> Vec<Case> {
    vec![
        Case::new("list: standard error cannot be written").args(&["list"]).stderr_to_full().succeeds(&[]),
        Case::new("inspect: an error while standard error cannot be written")
            .args(&["inspect", "no_such_robot"])
            .stderr_to_full()
            .fails(&[]),
        Case::new("params: warnings while standard error cannot be written")
            .args(&["params", "puma560_urdf"])
            .stderr_to_full()
            .succeeds(&[]),
        Case::new("ident: progress while standard error cannot be written")
            .file("d.csv", arx_csv(400))
            .args(&[
                "ident",
                "{dir}/d.csv",
                "--input",
                "u",
                "--output",
                "y",
                "--ts",
                "0.001",
                "--orders",
                "1..2",
                "--delays",
                "0..1",
            ])
            .stderr_to_full()
            .succeeds(&[]),
        Case::new("identify: notes while standard error cannot be written")
            .file("d.csv", emps_csv(2000))
            .args(&["identify", "emps", "--data", "{dir}/d.csv"])
            .stderr_to_full()
            .succeeds(&[]),
        Case::new("converge: a run while standard error cannot be written")
            .args(&["converge", "scara", "--duration", "0.2"])
            .stderr_to_full()
            .succeeds(&[]),
        Case::new("gen: code to a standard output that cannot be written")
            .args(&["gen", "scara"])
            .stdout_to_full()
            .fails(&["No space left"]),
        Case::new("list: a standard output that cannot be written")
            .args(&["list"])
            .stdout_to_full()
            .fails(&["No space"]),
        Case::new("inspect: a standard output that cannot be written")
            .args(&["inspect", "scara"])
            .stdout_to_full()
            .fails(&["No space"]),
        Case::new("eval --json: a standard output that cannot be written")
            .args(&["eval", "scara", "--q", "0,0,0,0", "--qd", "0,0,0,0", "--qdd", "0,0,0,0", "--json"])
            .stdout_to_full()
            .fails(&["No space"]),
        Case::new("both streams unwritable").args(&["list"]).stdout_to_full().stderr_to_full().fails(&[]),
    ]
}

fn usage_errors() -> Vec<Case> {
    vec![
        Case::new("no command").args(&[]).usage(&["Usage"]),
        Case::new("an unknown command").args(&["frobnicate"]).usage(&["frobnicate"]),
        Case::new("inspect without a robot").args(&["inspect"]).usage(&["ROBOT"]),
        Case::new("eval: --q without its value").args(&["eval", "scara", "--q"]).usage(&["--q"]),
        Case::new("gen: an unknown option").args(&["gen", "scara", "--bogus"]).usage(&["--bogus"]),
        Case::new("gen: --json without --stats").args(&["gen", "scara", "--json"]).usage(&["--stats"]),
        Case::new("converge: a period that is not a number")
            .args(&["converge", "scara", "--ts", "abc"])
            .usage(&["--ts"]),
        Case::new("ident without its data").args(&["ident"]).usage(&["<DATA.csv>"]),
        Case::new("identify without --data").args(&["identify", "emps"]).usage(&["--data"]),
        Case::new("d2c without coefficients").args(&["d2c"]).usage(&["Usage"]),
        Case::new("graph: an unknown format").args(&["graph", "scara", "--format", "jpeg"]).usage(&["jpeg"]),
        Case::new("--version is no error").args(&["--version"]).succeeds(&["symdyn"]),
        Case::new("--help is no error").args(&["--help"]).succeeds(&["Usage"]),
    ]
}

#[test]
fn files_streams_and_usage() {
    let cases: Vec<Case> = [outputs_onto_inputs(), missing_and_unreadable_inputs(), streams(), usage_errors()]
        .into_iter()
        .flatten()
        .collect();
    assert!(cases.len() >= 50, "{} cases", cases.len());
    run_all(cases);
}
