//! The benchmark's command line, parsed strictly: every argument is one of the flags below
//! followed by its value (or `--help`); an unknown or mistyped flag, a flag given twice, a
//! missing value or a value that does not parse is an error naming the flag and listing the
//! accepted ones, never ignored.

/// The flags that take a value, with the value's placeholder and meaning, for the usage text.
pub const FLAGS: &[(&str, &str, &str)] = &[
    (
        "--duration",
        "SECONDS",
        "simulated time of each throughput run (default 1000)",
    ),
    (
        "--reference-duration",
        "SECONDS",
        "simulated time of the error runs (default 100)",
    ),
    (
        "--repeat",
        "N",
        "throughput runs per case, best and median reported (default 3; 0 counts as 1)",
    ),
    (
        "--h-max",
        "SECONDS",
        "internal step of the runs (default: the model's h_max)",
    ),
    ("--seed", "INTEGER", "road seed (default: the model's seed)"),
    (
        "--speed",
        "KM/H",
        "driving speed (default: the model's speed)",
    ),
    (
        "--only",
        "CASE",
        "run one case (e.g. Soil/paper, case-insensitive) or `fmi` (only the FMI runs)",
    ),
    (
        "--dump",
        "FILE",
        "write the a1 samples of every case's error run to FILE",
    ),
];

/// The settings of a benchmark run.
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// `--duration`, s.
    pub duration: f64,
    /// `--reference-duration`, s.
    pub reference_duration: f64,
    /// `--repeat`, as given (the caller counts 0 as 1).
    pub repeat: usize,
    /// `--h-max`, s.
    pub h_max: f64,
    /// `--seed`.
    pub seed: i32,
    /// `--speed`, km/h.
    pub speed_kmh: f64,
    /// `--only`, as given.
    pub only: Option<String>,
    /// `--dump`, the file.
    pub dump: Option<String>,
}

/// What the command line asks for.
#[derive(Debug, Clone, PartialEq)]
pub enum Command {
    /// Run the benchmark with these settings.
    Run(Options),
    /// `--help` (or `-h`): print [`usage`] and stop.
    Help,
}

/// The usage text: the synopsis and every accepted flag.
pub fn usage() -> String {
    let mut s = String::from(
        "usage: cargo run --release --bin bench -- [FLAG VALUE]...\n\naccepted flags:\n",
    );
    for (flag, value, meaning) in FLAGS {
        s.push_str(&format!("  {:<30} {meaning}\n", format!("{flag} {value}")));
    }
    s.push_str(&format!("  {:<30} print this text\n", "--help, -h"));
    s
}

/// An error naming what is wrong, followed by the accepted flags.
fn error(message: String) -> String {
    format!("bench: {message}\n\n{}", usage())
}

/// A finite number (s, km/h).
fn number(flag: &str, value: &str) -> Result<f64, String> {
    match value.parse::<f64>() {
        Ok(x) if x.is_finite() => Ok(x),
        _ => Err(format!("{flag} {value:?}: not a finite number")),
    }
}

/// Parses the arguments after the program name. `defaults` gives every setting a flag does
/// not; `only_choices` are the values `--only` accepts (compared ignoring ASCII case).
pub fn parse<I>(args: I, defaults: Options, only_choices: &[&str]) -> Result<Command, String>
where
    I: IntoIterator<Item = String>,
{
    let mut o = defaults;
    let mut seen: Vec<&'static str> = Vec::new();
    let mut args = args.into_iter();
    while let Some(arg) = args.next() {
        if arg == "--help" || arg == "-h" {
            return Ok(Command::Help);
        }
        let Some(&(flag, _, _)) = FLAGS.iter().find(|(f, _, _)| *f == arg) else {
            let message = match arg.split_once('=') {
                Some((f, v)) if FLAGS.iter().any(|(g, _, _)| *g == f) => {
                    format!("{arg:?}: write the value after a space, `{f} {v}`")
                }
                _ if arg.starts_with('-') => format!("unknown flag {arg:?}"),
                _ => format!("unexpected argument {arg:?} (every value follows its flag)"),
            };
            return Err(error(message));
        };
        if seen.contains(&flag) {
            return Err(error(format!("{flag} given twice")));
        }
        seen.push(flag);
        let value = match args.next() {
            Some(v) if !v.starts_with("--") => v,
            _ => return Err(error(format!("{flag} needs a value"))),
        };
        let parsed = match flag {
            "--duration" => number(flag, &value).map(|x| o.duration = x),
            "--reference-duration" => number(flag, &value).map(|x| o.reference_duration = x),
            "--h-max" => number(flag, &value).map(|x| o.h_max = x),
            "--speed" => number(flag, &value).map(|x| o.speed_kmh = x),
            "--repeat" => value
                .parse()
                .map(|n| o.repeat = n)
                .map_err(|_| format!("{flag} {value:?}: not a whole number >= 0")),
            "--seed" => value
                .parse()
                .map(|n| o.seed = n)
                .map_err(|_| format!("{flag} {value:?}: not a 32-bit integer")),
            "--only" => {
                if only_choices.iter().any(|c| c.eq_ignore_ascii_case(&value)) {
                    o.only = Some(value);
                    Ok(())
                } else {
                    Err(format!(
                        "{flag} {value:?}: no such case (accepted: {})",
                        only_choices.join(", ")
                    ))
                }
            }
            "--dump" => {
                o.dump = Some(value);
                Ok(())
            }
            _ => unreachable!("every flag of FLAGS is handled"),
        };
        parsed.map_err(error)?;
    }
    Ok(Command::Run(o))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn defaults() -> Options {
        Options {
            duration: 1000.0,
            reference_duration: 100.0,
            repeat: 3,
            h_max: 1e-3,
            seed: 1,
            speed_kmh: 10.0,
            only: None,
            dump: None,
        }
    }

    const CHOICES: &[&str] = &["Soil/paper", "Rigid/paper", "fmi"];

    fn run(args: &[&str]) -> Result<Command, String> {
        parse(args.iter().map(|a| a.to_string()), defaults(), CHOICES)
    }

    fn options(args: &[&str]) -> Options {
        match run(args) {
            Ok(Command::Run(o)) => o,
            other => panic!("{args:?}: {other:?}"),
        }
    }

    /// The error of `args`, checked to list every accepted flag.
    fn error_of(args: &[&str]) -> String {
        let e = run(args).expect_err("an error");
        for (flag, _, _) in FLAGS {
            assert!(e.contains(flag), "{e} does not list {flag}");
        }
        e
    }

    #[test]
    fn no_arguments_give_the_defaults() {
        assert_eq!(options(&[]), defaults());
    }

    #[test]
    fn every_flag_sets_its_setting() {
        let o = options(&[
            "--duration",
            "2",
            "--reference-duration",
            "3.5",
            "--repeat",
            "1",
            "--h-max",
            "0.0005",
            "--seed",
            "-6",
            "--speed",
            "11",
            "--only",
            "soil/PAPER",
            "--dump",
            "a1.txt",
        ]);
        assert_eq!(
            o,
            Options {
                duration: 2.0,
                reference_duration: 3.5,
                repeat: 1,
                h_max: 0.0005,
                seed: -6,
                speed_kmh: 11.0,
                only: Some("soil/PAPER".into()),
                dump: Some("a1.txt".into()),
            }
        );
        assert_eq!(options(&["--only", "FMI"]).only.as_deref(), Some("FMI"));
        assert_eq!(options(&["--repeat", "0"]).repeat, 0);
        assert_eq!(options(&["--duration", "1e3"]).duration, 1000.0);
    }

    #[test]
    fn help_wins() {
        assert_eq!(run(&["--help"]), Ok(Command::Help));
        assert_eq!(run(&["--seed", "2", "-h"]), Ok(Command::Help));
        let u = usage();
        for (flag, value, _) in FLAGS {
            assert!(u.contains(&format!("{flag} {value}")), "{u}");
        }
    }

    #[test]
    fn unknown_and_mistyped_flags_are_errors() {
        assert!(error_of(&["--durration", "5"]).contains("unknown flag \"--durration\""));
        assert!(error_of(&["--Duration", "5"]).contains("unknown flag"));
        assert!(error_of(&["-d", "5"]).contains("unknown flag \"-d\""));
        assert!(error_of(&["--seed", "2", "--verbose"]).contains("unknown flag \"--verbose\""));
        let e = error_of(&["--duration=5"]);
        assert!(e.contains("`--duration 5`"), "{e}");
        let e = error_of(&["5"]);
        assert!(e.contains("unexpected argument \"5\""), "{e}");
        let e = error_of(&["--seed", "2", "3"]);
        assert!(e.contains("unexpected argument \"3\""), "{e}");
    }

    #[test]
    fn missing_values_are_errors() {
        for flag in FLAGS.iter().map(|(f, _, _)| *f) {
            let e = error_of(&[flag]);
            assert!(e.contains(&format!("{flag} needs a value")), "{e}");
        }
        let e = error_of(&["--dump", "--only", "fmi"]);
        assert!(e.contains("--dump needs a value"), "{e}");
    }

    #[test]
    fn unparsable_values_are_errors() {
        let cases: &[(&[&str], &str)] = &[
            (
                &["--duration", "ten"],
                "--duration \"ten\": not a finite number",
            ),
            (&["--duration", ""], "--duration \"\": not a finite number"),
            (&["--reference-duration", "nan"], "--reference-duration"),
            (&["--h-max", "inf"], "--h-max \"inf\": not a finite number"),
            (&["--speed", "10km/h"], "--speed"),
            (&["--repeat", "2.5"], "--repeat \"2.5\": not a whole number"),
            (&["--repeat", "-1"], "--repeat"),
            (&["--seed", "1.5"], "--seed \"1.5\": not a 32-bit integer"),
            (&["--seed", "99999999999"], "--seed"),
            (
                &["--only", "Soil/papr"],
                "--only \"Soil/papr\": no such case",
            ),
        ];
        for (args, expected) in cases {
            let e = error_of(args);
            assert!(e.contains(expected), "{args:?}: {e}");
        }
        assert!(error_of(&["--only", "x"]).contains("Soil/paper, Rigid/paper, fmi"));
    }

    #[test]
    fn a_flag_given_twice_is_an_error() {
        let e = error_of(&["--seed", "1", "--speed", "5", "--seed", "2"]);
        assert!(e.contains("--seed given twice"), "{e}");
    }
}
