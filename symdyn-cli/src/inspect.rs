//! `symdyn inspect`: the symbolic model printed in readable form, like the paper's Appendix 1.

use std::io::Write;
use std::time::Duration;

use anyhow::{Result, anyhow};
use indicatif::{ProgressBar, ProgressStyle};
use symdyn::dynamics::sized::{BoundedModel, ModelParts, Progress, SizeError, Stage, derive_bounded};
use symdyn::expr::{LinExpr, Names, format_coeff, linexpr_to_string, poly_to_string};
use symdyn::robot::{DhConvention, JointGeometry, JointKind, Robot};

use crate::args::RobotArgs;

/// Arguments of `symdyn inspect`.
#[derive(Debug, Clone, clap::Args)]
pub struct InspectArgs {
    /// The robot.
    #[command(flatten)]
    pub robot: RobotArgs,
    /// Which parts of the model to print, comma-separated.
    #[arg(long, value_enum, value_delimiter = ',', default_value = "inertia,coriolis,gravity")]
    pub terms: Vec<Term>,
    /// Derive the rigid-body model only, without armature and friction parameters.
    #[arg(long)]
    pub no_drives: bool,
    /// Refuse a model whose derivation would hold more than N terms at once (a term: a coefficient times a product
    /// of sines, cosines, positions and velocities, in one parameter's column; the largest intermediate product
    /// counts too), as estimated from the models of the first joints before the whole is derived. General geometry
    /// multiplies the size by 3 to 7 per joint; memory takes about 100 bytes a term.
    #[arg(long, value_name = "N", default_value_t = DEFAULT_MAX_TERMS)]
    pub max_terms: usize,
}

/// The default of `--max-terms`: a derivation of this size takes about 0.45 GB (measured on general chains).
pub const DEFAULT_MAX_TERMS: usize = 4_000_000;

/// A part of the model that `inspect` can print.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Term {
    /// The inertia matrix entries `D_ij`, upper triangle.
    Inertia,
    /// The Christoffel terms `D_ijk` (`j ≤ k`) of the Coriolis and centripetal torques.
    Coriolis,
    /// The gravity torques `D_i`.
    Gravity,
    /// The Slotine–Li regressor `Y`, row by row, column by column.
    Regressor,
}

/// Derives the model within the term limit, showing progress on stderr, and prints the header and the requested terms.
pub fn run(args: &InspectArgs, out: &mut impl Write) -> Result<()> {
    let loaded = args.robot.load()?;
    let robot = if args.no_drives { loaded.without_drives() } else { loaded };
    let parts = ModelParts {
        inertia: args.terms.contains(&Term::Inertia),
        christoffel: args.terms.contains(&Term::Coriolis),
        gravity: args.terms.contains(&Term::Gravity),
        regressor: args.terms.contains(&Term::Regressor),
    };
    let bar = progress_bar();
    let derived =
        derive_bounded(&robot, parts, args.max_terms, |p| bar.set_message(progress_message(p, args.max_terms)));
    let model = derived.map_err(|e| {
        bar.finish_and_clear();
        match e {
            SizeError::TooLarge { .. } => anyhow!(
                "cannot derive the model of `{}`: {e}; --max-terms N raises the limit (memory: about 100 bytes a term)",
                robot.name
            ),
            other => anyhow!("cannot derive the model of `{}`: {other}", robot.name),
        }
    })?;
    bar.set_message(format!("printing {} terms", model.terms));
    let names = model.names();
    let printed = (|| {
        write_header(&robot, &model, args.max_terms, out)?;
        // Print in the paper's order whatever order the user gave.
        for term in [Term::Inertia, Term::Coriolis, Term::Gravity, Term::Regressor] {
            if args.terms.contains(&term) {
                writeln!(out)?;
                match term {
                    Term::Inertia => write_inertia(&model, &names, out)?,
                    Term::Coriolis => write_christoffel(&model, &names, out)?,
                    Term::Gravity => write_gravity(&model, &names, out)?,
                    Term::Regressor => write_regressor(&model, &names, out)?,
                }
            }
        }
        Ok(())
    })();
    bar.finish_and_clear();
    printed
}

/// A spinner with a message on stderr; indicatif hides it when stderr is not a terminal.
fn progress_bar() -> ProgressBar {
    let bar = ProgressBar::new_spinner();
    bar.set_style(
        ProgressStyle::with_template("{spinner} {elapsed} {msg}").unwrap_or_else(|_| ProgressStyle::default_spinner()),
    );
    bar.enable_steady_tick(Duration::from_millis(120));
    bar
}

/// "estimating the size from the first 5 of 20 joints: Christoffel terms, row 3 of 5; 12345 terms (limit …)".
fn progress_message(p: &Progress, limit: usize) -> String {
    let what = if p.joints < p.dof {
        format!("estimating the size from the first {} of {} joints", p.joints, p.dof)
    } else {
        format!("deriving the model of all {} joints", p.dof)
    };
    let row = if p.stage == Stage::Christoffel { format!(", row {} of {}", p.done, p.steps) } else { String::new() };
    format!("{what}: {}{row}; {} terms (limit {limit})", p.stage, p.terms)
}

/// Robot name, joints, frame convention, parameters, geometric symbols and gravity.
fn write_header(robot: &Robot, model: &BoundedModel, limit: usize, out: &mut impl Write) -> Result<()> {
    let kinds: Vec<&str> = robot
        .joints
        .iter()
        .map(|j| match j.kind {
            JointKind::Revolute => "R",
            JointKind::Prismatic => "P",
        })
        .collect();
    writeln!(out, "robot: {}", robot.name)?;
    writeln!(out, "degrees of freedom: {}", robot.dof())?;
    writeln!(out, "joints: {} (R revolute, P prismatic)", kinds.join(" "))?;
    writeln!(out, "frames: {}", convention(robot))?;
    let drives = drive_terms(robot);
    writeln!(
        out,
        "standard parameters: {} (10 inertial per link{})",
        model.layout.len(),
        if drives.is_empty() { String::new() } else { format!("; drive terms per joint: {}", drives.join(", ")) }
    )?;
    if model.symbols.names.is_empty() {
        writeln!(out, "geometric symbols: none")?;
    } else {
        let symbols: Vec<String> = model
            .symbols
            .names
            .iter()
            .zip(&model.symbols.values)
            .map(|(n, v)| format!("{n} = {}", format_coeff(*v)))
            .collect();
        writeln!(out, "geometric symbols: {}", symbols.join(", "))?;
    }
    let gravity: Vec<String> = robot
        .gravity
        .iter()
        .map(|g| match &g.symbol {
            Some(name) => format!("{name} = {}", format_coeff(g.value)),
            None => format_coeff(g.value),
        })
        .collect();
    writeln!(out, "gravity (base frame, m/s^2): ({})", gravity.join(", "))?;
    writeln!(out, "size: {} terms derived (limit {limit}, see --max-terms)", model.terms)?;
    writeln!(out, "notation: Si = sin qi, Ci = cos qi, qdi = dqi/dt; parameters about the link-frame origin")?;
    Ok(())
}

/// The frame convention of the description: one DH convention, general (URDF) frames, or a mix.
fn convention(robot: &Robot) -> &'static str {
    let of = |g: &JointGeometry| match g {
        JointGeometry::Dh { convention: DhConvention::Standard, .. } => "standard DH",
        JointGeometry::Dh { convention: DhConvention::Modified, .. } => "modified DH",
        JointGeometry::Frame { .. } => "general frames (URDF origin and axis)",
    };
    let mut kinds = robot.joints.iter().map(|j| of(&j.geometry));
    match kinds.next() {
        None => "none (no joints)",
        Some(first) if kinds.all(|k| k == first) => first,
        Some(_) => "mixed (DH rows and general frames)",
    }
}

/// The names of the drive terms the model carries.
fn drive_terms(robot: &Robot) -> Vec<&'static str> {
    let t = robot.drive_terms;
    [(t.armature, "armature IA"), (t.viscous, "viscous FV"), (t.coulomb, "Coulomb FC"), (t.offset, "offset FO")]
        .into_iter()
        .filter_map(|(on, name)| on.then_some(name))
        .collect()
}

/// The label of an indexed entry, 1-based: `D112`; with 10 or more joints the indices are comma-separated (`D1,10,2`).
fn label(prefix: &str, dof: usize, indices: &[usize]) -> String {
    let parts: Vec<String> = indices.iter().map(|i| (i + 1).to_string()).collect();
    format!("{prefix}{}", parts.join(if dof >= 10 { "," } else { "" }))
}

/// One line about the entries that were skipped because they are zero.
fn write_zero_count(out: &mut impl Write, zeros: usize, total: usize, what: &str) -> Result<()> {
    writeln!(out, "({zeros} of {total} {what} are zero)")?;
    Ok(())
}

/// `D_ij`, `i ≤ j`, nonzero only.
fn write_inertia(model: &BoundedModel, names: &Names, out: &mut impl Write) -> Result<()> {
    let n = model.dof();
    writeln!(out, "Inertia matrix H = [D_ij], upper triangle (D_ji = D_ij):")?;
    let zero = LinExpr::zero();
    let mut zeros = 0;
    for i in 0..n {
        for j in i..n {
            let e = model.inertia_term(i, j).unwrap_or(&zero);
            if e.is_zero() {
                zeros += 1;
            } else {
                writeln!(out, "{} = {}", label("D", n, &[i, j]), linexpr_to_string(e, names))?;
            }
        }
    }
    write_zero_count(out, zeros, n * (n + 1) / 2, "D_ij")
}

/// `D_ijk`, `j ≤ k`, nonzero only.
fn write_christoffel(model: &BoundedModel, names: &Names, out: &mut impl Write) -> Result<()> {
    let n = model.dof();
    writeln!(out, "Christoffel terms D_ijk, j <= k (D_ikj = D_ijk; C_ij = sum_k D_ijk qdk):")?;
    let zero = LinExpr::zero();
    let mut zeros = 0;
    for i in 0..n {
        for j in 0..n {
            for k in j..n {
                let e = model.christoffel_term(i, j, k).unwrap_or(&zero);
                if e.is_zero() {
                    zeros += 1;
                } else {
                    writeln!(out, "{} = {}", label("D", n, &[i, j, k]), linexpr_to_string(e, names))?;
                }
            }
        }
    }
    write_zero_count(out, zeros, n * n * (n + 1) / 2, "D_ijk")
}

/// `D_i`, nonzero only.
fn write_gravity(model: &BoundedModel, names: &Names, out: &mut impl Write) -> Result<()> {
    let n = model.dof();
    writeln!(out, "Gravity torques D_i:")?;
    let mut zeros = 0;
    for (i, e) in model.gravity.iter().enumerate() {
        if e.is_zero() {
            zeros += 1;
        } else {
            writeln!(out, "{} = {}", label("D", n, &[i]), linexpr_to_string(e, names))?;
        }
    }
    write_zero_count(out, zeros, n, "D_i")
}

/// The regressor rows column by column, `Y1,XX2 = …`, nonzero entries only.
fn write_regressor(model: &BoundedModel, names: &Names, out: &mut impl Write) -> Result<()> {
    let n = model.dof();
    writeln!(out, "Slotine-Li regressor Y(q, qd, qrd, qrdd), tau_i = sum_k Y_i,k p_k:")?;
    let mut nonzero = 0;
    for (i, row) in model.regressor.iter().enumerate() {
        for (k, column) in row.columns() {
            if column.is_zero() {
                continue;
            }
            nonzero += 1;
            let param = names.params.get(*k).cloned().unwrap_or_else(|| format!("p{}", k + 1));
            writeln!(out, "{},{param} = {}", label("Y", n, &[i]), poly_to_string(column, names))?;
        }
    }
    let total = n * model.layout.len();
    write_zero_count(out, total - nonzero.min(total), total, "Y_i,k")
}
