//! Hostile inputs to `symdyn converge`, as a careless user gives them: sampling periods and durations that cannot
//! run (too short, too long, a run too large for memory or for the time it would take), scales, velocity filters
//! and payloads out of range or mistyped, strategy files that are malformed or do not fit the robot, robots
//! misspelt or without a compiled model, figures into a file and logs into a directory. Every refusal comes before
//! the simulation; the runs that succeed last 0.2 simulated seconds.

mod hostile;
use hostile::{Case, run_all};

/// `converge scara` with `extra` options.
fn scara(extra: &[&'static str]) -> Vec<&'static str> {
    let mut args = vec!["converge", "scara"];
    args.extend_from_slice(extra);
    args
}

/// A case with a strategy file `s.toml` for a short SCARA run.
fn strategy(name: &str, text: &str) -> Case {
    Case::new(name).file("s.toml", text).args(&scara(&["--strategy", "{dir}/s.toml", "--duration", "0.2"]))
}

/// Option values the argument parser refuses (exit code 2), each naming the option.
fn usage_cases() -> Vec<Case> {
    let mut cases = Vec::new();
    for (option, value) in [
        ("--ts", "0"),
        ("--ts", "-0.005"),
        ("--ts", "nan"),
        ("--ts", "inf"),
        ("--ts", "5ms"),
        ("--duration", "0"),
        ("--duration", "-60"),
        ("--duration", "NaN"),
        ("--scale", "0"),
        ("--scale", "inf"),
        ("--velocity-cutoff", "0"),
        ("--velocity-cutoff", "-50"),
    ] {
        cases.push(
            Case::new(&format!("converge: {option} {value}"))
                .args(&["converge", "scara", option, value])
                .usage(&[option, value])
                .within(10),
        );
    }
    cases.push(
        Case::new("converge: --payload-inertia without --payload")
            .args(&scara(&["--payload-inertia", "0.1,0,0,0.1,0,0.1"]))
            .usage(&["--payload"])
            .within(10),
    );
    cases.push(
        Case::new("converge: --payload with --strategy")
            .file("s.toml", "")
            .args(&scara(&["--payload", "1", "--strategy", "{dir}/s.toml"]))
            .usage(&["--payload", "--strategy"])
            .within(10),
    );
    cases.push(
        Case::new("converge: --multistep with --payload")
            .args(&["converge", "puma560", "--multistep", "--payload", "1"])
            .usage(&["--multistep", "--payload"])
            .within(10),
    );
    cases.push(
        Case::new("converge: a plot format that does not exist")
            .args(&scara(&["--plot", "{dir}/figs", "--plot-format", "gif"]))
            .usage(&["--plot-format", "gif"])
            .within(10),
    );
    cases
}

/// Sampling periods, durations, scales and filters in range for the parser but not for a run: refused before it.
fn range_cases() -> Vec<Case> {
    vec![
        Case::new("converge: a sampling period longer than the run")
            .args(&scara(&["--ts", "0.5", "--duration", "0.2"]))
            .fails(&["--ts and --duration", "sampling period 0.5 s is longer than the run (0.2 s)"])
            .within(10),
        Case::new("converge: a sampling period of ten seconds")
            .args(&scara(&["--ts", "10"]))
            .fails(&["--ts", "10.0 s is too long for the reference motion", "at most 0.2 s"])
            .within(10),
        Case::new("converge: a nanosecond sampling period for a second")
            .args(&scara(&["--ts", "1e-9", "--duration", "1"]))
            .fails(&["--ts and --duration", "1000000001 samples", "GB of log", "the limit is 2.0 GB of log"])
            .within(10),
        Case::new("converge: a microsecond sampling period for the default minute")
            .args(&scara(&["--ts", "1e-6"]))
            .fails(&["--ts and --duration", "60000001 samples", "of log"])
            .within(10),
        Case::new("converge: a sampling period of 1e-300 s")
            .args(&scara(&["--ts", "1e-300", "--duration", "0.2"]))
            .fails(&["--ts and --duration", "1e-300", "years of computing"])
            .within(10),
        Case::new("converge: a billion seconds")
            .args(&scara(&["--duration", "1e9"]))
            .fails(&["--ts and --duration", "1000000000.0 s", "integration steps", "of computing"])
            .within(10),
        Case::new("converge: a billion seconds with --multistep")
            .args(&["converge", "puma560", "--multistep", "--duration", "1e9"])
            .fails(&["--ts and --duration", "integration steps"])
            .within(10),
        Case::new("converge: --multistep with a ten-second period")
            .args(&["converge", "puma560", "--multistep", "--ts", "10", "--duration", "20"])
            .fails(&["--ts", "too long for the reference motion"])
            .within(10),
        Case::new("converge: a billion seconds with --payload")
            .args(&scara(&["--payload", "1", "--duration", "1e9"]))
            .fails(&["--ts and --duration", "integration steps"])
            .within(10),
        Case::new("converge: a scale of 1e308")
            .args(&scara(&["--scale", "1e308", "--duration", "0.2"]))
            .fails(&["--scale", "1e308", "[0.001, 1000]"])
            .within(10),
        Case::new("converge: a scale of 1e-9")
            .args(&scara(&["--scale", "1e-9", "--duration", "0.2"]))
            .fails(&["--scale", "1e-9", "[0.001, 1000]"])
            .within(10),
        Case::new("converge: a velocity filter of 1e-300 Hz")
            .args(&scara(&["--sensing", "ideal", "--velocity-cutoff", "1e-300", "--duration", "0.2"]))
            .fails(&["--velocity-cutoff", "1e-300", "fastest harmonic"])
            .within(10),
        Case::new("converge: a velocity filter below the motion")
            .args(&["converge", "puma560_3dof", "--sensing", "ideal", "--velocity-cutoff", "0.1", "--duration", "0.2"])
            .fails(&["--velocity-cutoff", "0.1", "fastest harmonic"])
            .within(10),
        // With the exact velocity the prediction's drive model (the torque the drives deliver, clamped to their
        // limits) keeps even 1000× estimates from diverging in a second; the filtered difference does not.
        Case::new("converge: estimates a thousand times too large diverge, named")
            .args(&scara(&["--sensing", "ideal", "--scale", "1000", "--duration", "1", "--velocity-cutoff", "20"]))
            .fails(&["the convergence run of `scara` failed", "diverged at t = ", "of q3", "divergence bounds"])
            .within(60),
    ]
}

/// Loads that are not bodies, or not written as the option says.
fn payload_cases() -> Vec<Case> {
    let payload = |name: &str, value: &'static str, words: &[&str]| {
        Case::new(name).args(&scara(&["--payload", value, "--duration", "0.2"])).fails(words).within(10)
    };
    let inertia = |name: &str, value: &'static str, words: &[&str]| {
        Case::new(name)
            .args(&scara(&["--payload", "1", "--payload-inertia", value, "--duration", "0.2"]))
            .fails(words)
            .within(10)
    };
    vec![
        payload("converge: a payload of no mass", "0", &["--payload", "mass must be positive (kg), got 0.0"]),
        payload("converge: a payload of negative mass", "-2", &["--payload", "mass must be positive (kg), got -2.0"]),
        payload("converge: a payload of NaN kg", "nan", &["--payload", "`nan` is not a finite number (entry 1)"]),
        payload("converge: a payload with units", "2kg", &["--payload", "`2kg` is not a number (entry 1)"]),
        payload("converge: a payload with two values", "1,2", &["--payload has 2 values", "MASS,CX,CY,CZ"]),
        payload("converge: a payload with three values", "1,0,0", &["--payload has 3 values"]),
        payload("converge: a payload with semicolons", "1;0;0;0", &["--payload", "`1;0;0;0` is not a number"]),
        payload("converge: an empty payload", "", &["--payload is empty"]),
        payload("converge: a payload of 1e300 kg", "1e300", &["--payload", "1e300", "the robot's own mass"]),
        payload("converge: a payload a kilometre away", "1,1000,0,0", &["--payload", "1000.0", "at most 2 m"]),
        payload(
            "converge: a payload at infinity",
            "1,0,inf,0",
            &["--payload", "`inf` is not a finite number (entry 3)"],
        ),
        inertia(
            "converge: an inertia no body has",
            "1,0,0,0,0,0",
            &["--payload-inertia", "not the inertia of a body about its centre of mass"],
        ),
        inertia("converge: an inertia of three values", "1,2,3", &["--payload-inertia has 3 values", "six"]),
        inertia(
            "converge: an inertia with NaN",
            "0.1,0,0,nan,0,0.1",
            &["--payload-inertia", "`nan` is not a finite number (entry 4)"],
        ),
    ]
}

/// Robots that do not exist or cannot run.
fn robot_cases() -> Vec<Case> {
    vec![
        Case::new("converge: a misspelt robot")
            .args(&["converge", "scarra", "--duration", "0.2"])
            .fails(&["scarra", "scara"])
            .within(10),
        Case::new("converge: a description file instead of a compiled robot")
            .file("arm.toml", "name = \"arm\"\n")
            .args(&["converge", "{dir}/arm.toml", "--duration", "0.2"])
            .fails(&["arm.toml"])
            .within(10),
        Case::new("converge: --multistep with the SCARA")
            .args(&scara(&["--multistep", "--duration", "0.2"]))
            .fails(&["--multistep runs puma560 only", "`scara`"])
            .within(10),
        Case::new("converge: --multistep with the 3-DOF PUMA")
            .args(&["converge", "puma560_3dof", "--multistep", "--duration", "0.2"])
            .fails(&["--multistep runs puma560 only", "`puma560_3dof`"])
            .within(10),
    ]
}

/// Strategy files that are malformed or do not fit the SCARA: each names the file, the place and the problem.
fn strategy_cases() -> Vec<Case> {
    vec![
        strategy("converge: a strategy with a broken table header", "[[stage]\nat = 0\n")
            .fails(&["--strategy", "s.toml", "line 1", "expected `]`"])
            .within(10),
        strategy("converge: a strategy with an unknown top-level key", "groupz = {}\n")
            .fails(&["s.toml", "line 1", "unknown field `groupz`"])
            .within(10),
        strategy("converge: a strategy with a misspelt stage key", "[[stage]]\nat = 0.0\nfreze = [\"all\"]\n")
            .fails(&["s.toml", "line 3", "unknown field `freze`"])
            .within(10),
        strategy("converge: a stage time as a word", "[[stage]]\nat = \"zero\"\nfreeze = [\"all\"]\n")
            .fails(&["s.toml", "line 2", "expected f64"])
            .within(10),
        strategy("converge: a stage without a time", "[[stage]]\nfreeze = [\"all\"]\n")
            .fails(&["s.toml", "missing field `at`"])
            .within(10),
        strategy("converge: a group with an unknown parameter", "[groups]\nwrist = [\"ZZ4\", \"ZZ9\"]\n")
            .fails(&["s.toml", "line 2", "\"ZZ9\"", "not a base parameter"])
            .within(10),
        strategy("converge: a pattern that matches nothing", "[groups]\nnone = [\"QQ*\"]\n")
            .fails(&["s.toml", "line 2", "\"QQ*\"", "matches no base parameter"])
            .within(10),
        strategy("converge: an empty group", "[groups]\nnone = []\n")
            .fails(&["s.toml", "line 2", "\"none\" is empty"])
            .within(10),
        strategy("converge: an unknown phase", "[[stage]]\nat = 0.0\nenable = { all = [\"accel\"] }\n")
            .fails(&["s.toml", "line 3", "\"accel\"", "the phases are"])
            .within(10),
        strategy("converge: an unknown group in a stage", "[[stage]]\nat = 0.0\nfreeze = [\"wrist\"]\n")
            .fails(&["s.toml", "line 3", "\"wrist\"", "not defined in [groups]"])
            .within(10),
        strategy("converge: a negative gain", "[[stage]]\nat = 0.0\nkp = { q1 = -5.0 }\n")
            .fails(&["s.toml", "line 3", "stage 1", "kp of \"q1\" to -5", "positive"])
            .within(10),
        strategy("converge: a NaN adaptation gain", "[[stage]]\nat = 0.0\ngamma_inverse = { all = nan }\n")
            .fails(&["s.toml", "line 3", "gamma_inverse", "NaN"])
            .within(10),
        strategy("converge: a gain of an unknown joint", "[[stage]]\nat = 0.0\nkd = { q9 = 1.0 }\n")
            .fails(&["s.toml", "line 3", "\"q9\"", "the model does not have"])
            .within(10),
        strategy("converge: a stage at NaN", "[[stage]]\nat = nan\nfreeze = [\"all\"]\n")
            .fails(&["s.toml", "line 2", "stage 1", "NaN", "finite"])
            .within(10),
        strategy("converge: a stage at a negative time", "[[stage]]\nat = -1.0\nfreeze = [\"all\"]\n")
            .fails(&["s.toml", "line 2", "stage 1", "non-negative"])
            .within(10),
        strategy(
            "converge: stages out of order",
            "[[stage]]\nat = 2.0\nfreeze = [\"all\"]\n\n[[stage]]\nat = 1.0\nenable = { all = [\"all\"] }\n",
        )
        .fails(&["s.toml", "line 6", "stage 2", "time order"])
        .within(10),
        strategy("converge: an empty stage", "[[stage]]\nname = \"wait\"\nat = 1.0\n")
            .fails(&["s.toml", "line 3", "stage 1 \"wait\" changes nothing"])
            .within(10),
        strategy("converge: a resume from a store never made", "[[stage]]\nat = 0.0\nresume = { all = \"x\" }\n")
            .fails(&["s.toml", "line 3", "\"x\"", "store"])
            .within(10),
        strategy("converge: a strategy that is not text", "\u{0}\u{1}[[").fails(&["s.toml", "line 1"]).within(10),
        Case::new("converge: a strategy file in UTF-16")
            .file("s.toml", [0xff_u8, 0xfe, b'a', 0])
            .args(&scara(&["--strategy", "{dir}/s.toml", "--duration", "0.2"]))
            .fails(&["cannot read --strategy", "s.toml", "UTF-8"])
            .within(10),
        Case::new("converge: a strategy that is a directory")
            .file("d/x", "")
            .args(&scara(&["--strategy", "{dir}/d", "--duration", "0.2"]))
            .fails(&["--strategy", "{dir}/d"])
            .within(10),
        strategy("converge: a stage after the end of the run", "[[stage]]\nat = 30.0\nfreeze = [\"all\"]\n")
            .warns(&["warning: --strategy", "s.toml", "stage 1 is at t = 30 s, after the end of the run", "never"])
            .within(60),
    ]
}

/// Outputs that are not where they can go, and short runs that succeed.
fn output_cases() -> Vec<Case> {
    vec![
        Case::new("converge: --plot into a file")
            .file("figs", "not a directory")
            .args(&scara(&["--plot", "{dir}/figs", "--duration", "0.2"]))
            .fails(&["--plot", "figs is a file", "directory"])
            .within(10),
        Case::new("converge: --plot under a file")
            .file("figs", "not a directory")
            .args(&scara(&["--plot", "{dir}/figs/sub", "--duration", "0.2"]))
            .fails(&["--plot", "figs/sub"])
            .within(10),
        Case::new("converge: --log into a directory")
            .file("logs/keep", "")
            .args(&scara(&["--log", "{dir}/logs", "--duration", "0.2"]))
            .fails(&["--log", "logs", "is a directory"])
            .within(10),
        Case::new("converge: --log into a missing directory")
            .args(&scara(&["--log", "{dir}/missing/run.csv", "--duration", "0.2"]))
            .fails(&["--log", "missing"])
            .within(10),
        Case::new("converge: a short SCARA run")
            .args(&scara(&["--duration", "0.2"]))
            .succeeds(&["worst judged error", "saturated samples"])
            .within(60),
        Case::new("converge: a short run with a log and figures")
            .args(&scara(&["--duration", "0.2", "--log", "{dir}/run.csv", "--plot", "{dir}/figs"]))
            .succeeds(&["worst judged error"])
            .within(60),
        Case::new("converge: a short payload run")
            .args(&scara(&["--payload", "2,0,0,0.05", "--duration", "0.2"]))
            .succeeds(&["M4"])
            .within(60),
        Case::new("converge: a short filtered-velocity run of the 3-DOF PUMA")
            .args(&["converge", "puma560_3dof", "--sensing", "ideal", "--velocity-cutoff", "50", "--duration", "0.2"])
            .succeeds(&["worst judged error"])
            .within(60),
        Case::new("converge: a short multistep run with logs and figures of both steps")
            .args(&[
                "converge",
                "puma560",
                "--multistep",
                "--duration",
                "0.2",
                "--log",
                "{dir}/run.csv",
                "--plot",
                "{dir}/figs",
                "--plot-format",
                "svg",
            ])
            .succeeds(&["step 1", "step 2"])
            .within(60),
        Case::new("converge: --multistep whose derived step-1 log exists")
            .file("step1_run.csv", "an earlier run\n")
            .args(&["converge", "puma560", "--multistep", "--duration", "0.1", "--log", "{dir}/run.csv"])
            .replaces("step1_run.csv")
            .warns(&["--log", "step1_run.csv", "exists and will be replaced"])
            .within(60),
        Case::new("converge: an empty strategy tunes everything")
            .file("s.toml", "# nothing\n")
            .args(&scara(&["--strategy", "{dir}/s.toml", "--duration", "0.2"]))
            .succeeds(&["worst judged error"])
            .within(60),
    ]
}

#[test]
fn hostile_converge() {
    let mut cases = usage_cases();
    cases.extend(range_cases());
    cases.extend(payload_cases());
    cases.extend(robot_cases());
    cases.extend(strategy_cases());
    cases.extend(output_cases());
    assert!(cases.len() >= 45, "{} cases", cases.len());
    run_all(cases);
}
