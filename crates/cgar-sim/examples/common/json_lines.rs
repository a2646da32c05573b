//! The command line both scenario examples share: one positional NAME (or `all`), each
//! scenario printed as one JSON line, errors as sentences on stderr.

use std::error::Error;
use std::process::ExitCode;

use serde_json::Value;

/// Parses the command line against `names` and prints the chosen scenarios.
pub fn run(
    name: &'static str,
    about: &'static str,
    names: &'static [&'static str],
    scenario: fn(&str) -> Result<Value, Box<dyn Error>>,
) -> ExitCode {
    let arg = clap::Arg::new("NAME")
        .help("The scenario to print (`all` prints every one, one JSON line each).")
        .default_value("all")
        .value_parser(clap::builder::PossibleValuesParser::new(
            std::iter::once("all").chain(names.iter().copied()),
        ));
    let matches = clap::Command::new(name)
        .version(env!("CARGO_PKG_VERSION"))
        .about(about)
        .arg(arg)
        .get_matches();
    let which = matches
        .get_one::<String>("NAME")
        .map_or("all", String::as_str);
    let chosen: Vec<&str> = match which {
        "all" => names.to_vec(),
        one => vec![one],
    };
    for id in chosen {
        match scenario(id).and_then(|v| Ok(serde_json::to_string(&v)?)) {
            Ok(line) => println!("{line}"),
            Err(e) => {
                eprintln!("error: {id}: {e}");
                return ExitCode::FAILURE;
            }
        }
    }
    ExitCode::SUCCESS
}
