//! `rbd-sim bench`: the subcommand over the timing code of [`crate::bench`] (one URDF) and
//! [`crate::scaling`] (generated chains), as a table or JSON.

use std::path::PathBuf;

use clap::Args;

use super::model_args::{
    FloatingBaseArg, JointOrderArg, MimicArg, load_model_with, mimic_reduction,
    reduced_configuration, reduces,
};

/// Arguments of `rbd-sim bench`.
#[derive(Args, Debug)]
pub struct BenchArgs {
    /// URDF file (not with `--scaling`).
    #[arg(
        long,
        value_name = "FILE",
        required_unless_present = "scaling",
        conflicts_with = "scaling"
    )]
    pub urdf: Option<PathBuf>,
    /// Time generated spatial chains instead of a URDF: RNEA, ABA, Jacobian, CRBA and the
    /// control step of every strategy on the dense and the recursive path (Markdown tables).
    #[arg(long)]
    pub scaling: bool,
    /// Chain sizes (joints) of `--scaling`, comma-separated.
    #[arg(long, value_name = "N,N,…", value_delimiter = ',', default_values_t = crate::scaling::DEFAULT_SIZES, requires = "scaling")]
    pub sizes: Vec<usize>,
    /// Frame for the Jacobian, J̇q̇ and the task (default: the last link of the tree walk).
    #[arg(long, value_name = "NAME")]
    pub frame: Option<String>,
    /// Sibling joint order (`--joint-order`).
    #[command(flatten)]
    pub joint_order: JointOrderArg,
    /// A floating base (`--floating-base`).
    #[command(flatten)]
    pub floating_base: FloatingBaseArg,
    /// Mimic joints as constraints (`--mimic`): times the reduced RNEA, CRBA, forward
    /// dynamics (Cholesky of the reduced M), N, Jacobian and J̇q̇ (not with `--scaling`).
    #[command(flatten)]
    pub mimic: MimicArg,
    /// Print JSON: {"robot", "dof", "results": {key: ns}, "allocations": {key: count}}; with
    /// `--scaling`, one object per chain: {"dof", "rnea", "aba", "jacobian", "crba": {"ns",
    /// "allocations"}, "steps": [{"strategy", "dense", "recursive"}]}.
    #[arg(long)]
    pub json: bool,
}

/// `rbd-sim bench`: times every hot path on `urdf`; `allocations` reads the binary's counter.
pub fn bench(args: &BenchArgs, allocations: &dyn Fn() -> usize) -> Result<(), String> {
    if args.scaling {
        if args.mimic.enabled {
            return Err("bench: --mimic applies to a URDF, not to --scaling".to_owned());
        }
        if let Some(bad) = args.sizes.iter().find(|n| **n == 0) {
            return Err(format!(
                "--sizes: a chain needs at least one joint, found {bad}"
            ));
        }
        let chains = crate::scaling::scaling(&args.sizes, allocations)?;
        if args.json {
            outln!(
                "{}",
                serde_json::to_string(&chains).map_err(|e| e.to_string())?
            );
        } else {
            outln!("{}", crate::scaling::markdown(&chains));
        }
        return Ok(());
    }
    let Some(urdf) = &args.urdf else {
        return Err("bench: --urdf FILE or --scaling is required".to_owned());
    };
    let model = load_model_with(urdf, args.joint_order, args.floating_base)?;
    let frame = match &args.frame {
        Some(name) => model
            .frame_index(name)
            .ok_or_else(|| format!("{}: --frame: no link named '{name}'", urdf.display()))?,
        None => model.frames().len() - 1,
    };
    let reduced = reduces(&model, args.mimic);
    let report = if reduced {
        let mut reduction = mimic_reduction(urdf, &model)?;
        let reduce = |q: &[f64]| reduced_configuration(&model, q);
        crate::bench::bench_mimic(&model, &mut reduction, &reduce, frame, allocations)
    } else {
        crate::bench::bench(&model, frame, allocations)
    }
    .map_err(|e| format!("{}: {e}", urdf.display()))?;
    if args.json {
        outln!(
            "{}",
            serde_json::to_string(&report).map_err(|e| e.to_string())?
        );
        return Ok(());
    }
    outln!(
        "{} ({} DOF), frame {}, {}-row task; median of {} batches of {} calls over {} states; instruction set {}",
        report.robot,
        report.dof,
        report.frame,
        report.task_rows,
        crate::bench::REPEATS,
        crate::bench::BATCH,
        crate::bench::STATES,
        report.instruction_set
    );
    let keys: &[&str] = if reduced {
        &crate::bench::MIMIC_KEYS
    } else {
        &crate::bench::KEYS
    };
    for &key in keys {
        if let (Some(ns), Some(allocs)) = (report.results.get(key), report.allocations.get(key)) {
            outln!("  {key:<13} {ns:>10.1} ns   {allocs} allocations");
        }
    }
    Ok(())
}
