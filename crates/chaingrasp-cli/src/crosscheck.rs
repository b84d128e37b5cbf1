//! `chaingrasp crosscheck`: random grasps decided by hull and by LP, compared.

use crate::common::{load, ModelArgs, WrenchArgs};
use anyhow::Result;
use chaingrasp::analysis::prepare;
use chaingrasp::closure::ClosureSettings;
use chaingrasp::crosscheck::crosscheck;
use chaingrasp::ContactSpec;
use clap::Args;
use std::process::ExitCode;

#[derive(Args)]
pub(crate) struct CrosscheckArgs {
    #[command(flatten)]
    model: ModelArgs,
    #[command(flatten)]
    wrench: WrenchArgs,
    /// Random grasps to draw.
    #[arg(long, default_value_t = 1000)]
    samples: usize,
    /// Seed of the (ChaCha8) stream.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Contacts: `auto`, a total N, or BODY=K,...
    #[arg(long, default_value = "auto")]
    contacts: String,
}

pub(crate) fn run(a: CrosscheckArgs) -> Result<ExitCode> {
    let (model, config) = load(&a.model)?;
    let settings = a.wrench.settings(config, a.model.spacing)?.build()?;
    let chaingrasp::analysis::Prepared {
        boundary, table, ..
    } = prepare(&model, &settings)?;
    let plan = ContactSpec::parse(&a.contacts)?.plan(&model)?;
    plan.validate(
        &chaingrasp::surface::BodyGraph::planar(&model),
        &boundary,
        table.primitives_per_point(),
    )?;
    let c = crosscheck(
        &table,
        &boundary,
        &plan,
        a.samples,
        a.seed,
        &ClosureSettings::default(),
    );
    say!(
        "model {}: {} random grasps of {} contacts, mu {}",
        model.name(),
        c.samples,
        plan.total_contacts(),
        a.wrench.mu
    );
    say!("force-closure by both       {}", c.both_fc);
    say!("not force-closure by both   {}", c.both_not_fc);
    say!(
        "disagreements in the band   {} (|Q| <= {:e} x largest wrench component)",
        c.disagree_in_band,
        c.band
    );
    say!("disagreements outside it    {}", c.disagree_outside_band);
    say!("LP undecided                {}", c.lp_undecided);
    for (status, k) in &c.undecided_statuses {
        say!("  {k} x {status}");
    }
    say!(
        "worst |LP ray quality - Q|  {:.3e} (relative, over grasps FC by both)",
        c.worst_quality_mismatch
    );
    Ok(if c.disagree_outside_band > 0 {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    })
}
