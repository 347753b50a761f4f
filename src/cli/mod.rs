//! The commands of the `rotorcrack` binary, one file each; `common` holds what they share.
//! [`Cli`] is the whole argument grammar (also parsed by the `cli_args` fuzz target).

use clap::{Parser, Subcommand};

pub mod bench;
pub mod campbell;
pub mod common;
pub mod cosim;
pub mod crack_flexibility;
pub mod identify;
pub mod material;
pub mod modal;
pub mod orders;
pub mod report;
pub mod ross;
pub mod simulate;
pub mod spectrum;
pub mod sweep;
pub mod timings;
pub mod track;
pub mod unbalance;

#[derive(Parser)]
#[command(
    name = "rotorcrack",
    version,
    about = "Cracked functionally graded rotor-bearing systems: modal and Campbell analysis"
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand)]
pub enum Command {
    /// Natural whirl frequencies, log decrements and whirl directions at one spin speed.
    Modal(modal::ModalArgs),
    /// Campbell diagram over a speed range: tracked modes, critical speeds, stability threshold.
    ///
    /// --csv: the diagram (speed, each mode's frequency, log decrement and whirl); --plot: the
    /// diagram with the excitation orders and critical speeds; --html: the rotor drawing, the
    /// diagram with values on hover, stability.
    Campbell(campbell::CampbellArgs),
    /// Graded material: E, ν, ρ through the radius and the effective section properties (paper Fig. 2).
    Material(material::MaterialArgs),
    /// Nondimensional local flexibility coefficients of a crack in the paper's SS/ZrO2 shaft
    /// (paper §4.2, Fig. 3), one point or a sweep.
    Lfc(crack_flexibility::LfcArgs),
    /// Steady unbalance response against speed (frequency domain): amplitude and phase at the
    /// disks and bearings, a Bode plot.
    ///
    /// --csv: the response at every speed and station; --plot: a Bode plot (amplitude and phase
    /// against speed); --html: the rotor drawing and the Bode plot with values on hover.
    Unbalance(unbalance::UnbalanceArgs),
    /// Order tracks (1X, 2X, 3X … at every disk and bearing) of the periodic steady state with
    /// breathing cracks, gravity and unbalance, by harmonic balance over a speed grid.
    ///
    /// -o F.json|F.csv: the tracks file (the format `track` writes and `identify --orders`
    /// reads); --csv: the same as CSV; --plot: Bode and polar plots of the first station;
    /// --html: the rotor drawing, Bode plots of every station and the polar plot; --json: the
    /// tracks file on standard output.
    Orders(orders::OrdersArgs),
    /// Time response with breathing cracks, gravity and unbalance, at constant speed or over a
    /// speed ramp: orbit, signal, spectrum.
    ///
    /// --csv: the samples (`-`: standard output): time, speed and angle, then the sensors:
    /// displacement and velocity of the first station (disk1 or midspan), displacement and
    /// force of each bearing, then each crack's opening; --plot: orbit, time signal and
    /// spectrum of the first station; --html: the rotor drawing, signals, orbit and spectrum;
    /// --json: a summary instead of text.
    Simulate(simulate::SimulateArgs),
    /// Crack maps: the lowest frequencies (ratio to the rotor without the crack) over a grid of
    /// crack positions, depths, orientations and temperature rises.
    ///
    /// --csv: every grid point; --plot: the maps (ratio against position × depth, one panel per
    /// mode, first orientation and temperature); --html: the rotor drawing and one map per mode
    /// with values on hover.
    Sweep(sweep::SweepArgs),
    /// Fit one or two cracks (position, depth, optionally orientation) and optionally a
    /// temperature rise to measured frequencies or spectrum peaks, with standard deviations and
    /// the alternatives the data cannot rule out.
    Identify(identify::IdentifyArgs),
    /// Resonance peaks of measured signals (CSV: time, sensors): interpolated frequency and its
    /// uncertainty per peak.
    Spectrum(spectrum::SpectrumArgs),
    /// Order tracking of signals (CSV: time, shaft angle, keyphasor or speed, displacement
    /// sensors): the 1X … KX vectors of every sensor against speed, with a noise estimate.
    ///
    /// -o F.json|F.csv: the tracks file; --plot: Bode and polar plots of one sensor; --html:
    /// Bode plots of every sensor and the polar plot; --json: the tracks on standard output.
    Track(track::TrackArgs),
    /// Run an FMI 2.0 co-simulation FMU (this project's or any other) with the built-in
    /// master and write its outputs as CSV.
    Cosim(cosim::CosimArgs),
    /// Read a rotor saved by ROSS 2.x (TOML or JSON) and write it as a rotorcrack model file.
    /// (Every command also takes a ROSS file directly as its MODEL.)
    ImportRoss(ross::ImportArgs),
    /// Write the model as a ROSS 2.x rotor file that `ross.Rotor.load` reads.
    ExportRoss(ross::ExportArgs),
    /// Time the solvers on the model and print the figures.
    Bench(bench::BenchArgs),
    /// The whole study on one interactive HTML page (offline): the rotor drawn, modes and
    /// animated mode shapes, Campbell diagram and stability, unbalance Bode plot, a crack map
    /// and, with --measured, the identification.
    Report(report::ReportArgs),
}

/// Run the parsed command.
/// Every subcommand: its name, the grammar of its own arguments alone (a `Command` of one
/// subcommand costs a fraction of the whole grammar's ~0.4 ms to build; see [`parse`]) and its
/// value from the parsed arguments.
macro_rules! subcommands {
    ($($name:literal => $variant:ident($args:ty)),* $(,)?) => {
        /// The names of the subcommands [`parse_one`] knows (a test compares them with [`Cli`]).
        #[cfg(test)]
        const SUBCOMMANDS: &[&str] = &[$($name),*];

        /// The arguments of the subcommand `name` alone, parsed without the binary's name and
        /// the subcommand's.
        fn one_grammar(name: &str) -> Option<clap::Command> {
            match name {
                $($name => Some(<$args as clap::Args>::augment_args(
                    clap::Command::new($name).no_binary_name(true),
                )),)*
                _ => None,
            }
        }

        /// The parsed command of subcommand `name` from its matches.
        fn one_command(name: &str, matches: &clap::ArgMatches) -> Option<Command> {
            match name {
                $($name => <$args as clap::FromArgMatches>::from_arg_matches(matches)
                    .ok()
                    .map(Command::$variant),)*
                _ => None,
            }
        }
    };
}

/// `args` (the whole command line) parsed by building only the named subcommand's arguments;
/// `None` when it does not name one, or does not parse.
pub fn parse_one(args: &[std::ffi::OsString]) -> Option<Cli> {
    let name = args.get(1)?.to_str()?;
    let matches = one_grammar(name)?.try_get_matches_from(&args[2..]).ok()?;
    one_command(name, &matches).map(|command| Cli { command })
}

subcommands! {
    "modal" => Modal(modal::ModalArgs),
    "campbell" => Campbell(campbell::CampbellArgs),
    "material" => Material(material::MaterialArgs),
    "lfc" => Lfc(crack_flexibility::LfcArgs),
    "unbalance" => Unbalance(unbalance::UnbalanceArgs),
    "orders" => Orders(orders::OrdersArgs),
    "simulate" => Simulate(simulate::SimulateArgs),
    "sweep" => Sweep(sweep::SweepArgs),
    "identify" => Identify(identify::IdentifyArgs),
    "spectrum" => Spectrum(spectrum::SpectrumArgs),
    "track" => Track(track::TrackArgs),
    "cosim" => Cosim(cosim::CosimArgs),
    "import-ross" => ImportRoss(ross::ImportArgs),
    "export-ross" => ExportRoss(ross::ExportArgs),
    "bench" => Bench(bench::BenchArgs),
    "report" => Report(report::ReportArgs),
}

/// The command line, parsed. Start-up is lazy: a command line that names a subcommand and asks
/// for no help is parsed with that subcommand's arguments alone ([`parse_one`]); help, version,
/// a missing or unknown subcommand and every error go through the whole grammar, so that their
/// text and exit status (2 for a usage error) are clap's for the whole CLI.
pub fn parse() -> Cli {
    let args: Vec<std::ffi::OsString> = std::env::args_os().collect();
    let help = |a: &std::ffi::OsString| {
        matches!(
            a.to_str(),
            Some("-h" | "--help" | "-V" | "--version" | "help")
        )
    };
    if !args.iter().skip(1).any(help)
        && let Some(cli) = parse_one(&args)
    {
        return cli;
    }
    <Cli as clap::Parser>::parse_from(args)
}

pub fn run(cli: Cli) -> rotorcrack::Result<()> {
    match cli.command {
        Command::Modal(a) => modal::run(a),
        Command::Campbell(a) => campbell::run(a),
        Command::Material(a) => material::run(a),
        Command::Lfc(a) => crack_flexibility::run(a),
        Command::Unbalance(a) => unbalance::run(a),
        Command::Orders(a) => orders::run(a),
        Command::Simulate(a) => simulate::run(a),
        Command::Sweep(a) => sweep::run(a),
        Command::Identify(a) => identify::run(a),
        Command::Spectrum(a) => spectrum::run(a),
        Command::Track(a) => track::run(a),
        Command::Cosim(a) => cosim::run(a),
        Command::ImportRoss(a) => ross::import(a),
        Command::ExportRoss(a) => ross::export(a),
        Command::Bench(a) => bench::run(a),
        Command::Report(a) => report::run(a),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;
    use std::ffi::OsString;

    /// Every argument's id, raw values and source, in a comparable form.
    fn summary(m: &clap::ArgMatches) -> Vec<String> {
        let mut ids: Vec<String> = m
            .ids()
            .map(|id| {
                let raw: Option<Vec<OsString>> = m
                    .get_raw(id.as_str())
                    .map(|v| v.map(|x| x.to_os_string()).collect());
                format!("{id} = {raw:?} from {:?}", m.value_source(id.as_str()))
            })
            .collect();
        ids.sort();
        ids
    }

    #[test]
    fn the_one_subcommand_grammars_are_every_subcommand() {
        let mut full: Vec<String> = Cli::command()
            .get_subcommands()
            .map(|c| c.get_name().to_string())
            .collect();
        let mut ours: Vec<String> = SUBCOMMANDS.iter().map(|s| s.to_string()).collect();
        full.sort();
        ours.sort();
        assert_eq!(full, ours);
    }

    #[test]
    fn a_subcommand_alone_parses_as_the_whole_grammar_does() {
        let lines = [
            "modal",
            "modal --speed-rpm 3000 --json",
            "campbell --speeds-rpm 0:12000:40 --orders 1,2 --json",
            "campbell model.toml --modes 6 --plot c.png",
            "unbalance --speeds-rpm 500:15000:200 --at-node 3 --at-node 5",
            "unbalance --csv - --damping-ratio 0.02",
            "simulate --crack 0.35:0.5:0 --csv -",
            "sweep --orientation-deg 90",
            "lfc",
            "material",
            "export-ross out.toml",
            "identify --json",
        ];
        for line in lines {
            let args: Vec<OsString> = std::iter::once("rotorcrack")
                .chain(line.split_whitespace())
                .map(OsString::from)
                .collect();
            let whole = Cli::command().try_get_matches_from(&args);
            let name = line.split_whitespace().next().unwrap();
            let alone = one_grammar(name).unwrap().try_get_matches_from(&args[2..]);
            match (whole, alone) {
                (Ok(whole), Ok(alone)) => {
                    let (sub, whole_sub) = whole.subcommand().expect("a subcommand");
                    assert_eq!(sub, name);
                    assert_eq!(summary(whole_sub), summary(&alone), "{line}");
                    assert!(parse_one(&args).is_some(), "{line}");
                }
                // a line the grammar refuses must be refused alone too (and then goes through
                // the whole grammar for clap's message)
                (Err(_), Err(_)) => assert!(parse_one(&args).is_none(), "{line}"),
                (whole, alone) => panic!(
                    "{line}: whole grammar {:?}, alone {:?}",
                    whole.err().map(|e| e.kind()),
                    alone.err().map(|e| e.kind())
                ),
            }
        }
    }
}
