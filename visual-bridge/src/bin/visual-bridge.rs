//! `visual-bridge`: wires the command line to [`visual_bridge::run`].

use clap::Parser;

fn main() -> anyhow::Result<()> {
    let args = visual_bridge::BridgeArgs::parse();
    let s = visual_bridge::run(&args)?;
    eprintln!("{}", s.describe());
    Ok(())
}
