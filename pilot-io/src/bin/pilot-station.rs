//! `pilot-station`: wires the command line to [`pilot_io::run`].

use clap::Parser;

fn main() -> anyhow::Result<()> {
    let args = pilot_io::StationArgs::parse();
    let s = pilot_io::run(&args)?;
    eprintln!("{}", s.describe());
    Ok(())
}
