//! The command lines the docs show against the command line itself: every `rotorcrack SUB …`
//! and `cargo run --release -- SUB …` in README.md and docs/*.md names a subcommand that exists,
//! and each `--flag` on it is one that subcommand takes (its `--help`). A flag that is renamed
//! or dropped then fails here, not in a newcomer's terminal.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;
use std::process::Command;

fn help(args: &[&str]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_rotorcrack"))
        .args(args)
        .output()
        .expect("run rotorcrack");
    assert!(out.status.success(), "rotorcrack {args:?} failed");
    String::from_utf8(out.stdout).expect("UTF-8 help")
}

/// Every subcommand and the long flags it takes, read off `--help`.
fn flags_of_subcommands() -> BTreeMap<String, BTreeSet<String>> {
    let top = help(&["--help"]);
    let commands: Vec<String> = top
        .split("Commands:")
        .nth(1)
        .expect("rotorcrack --help lists its commands")
        .lines()
        .skip(1)
        .take_while(|l| !l.trim().is_empty())
        .filter_map(|l| l.split_whitespace().next().map(str::to_string))
        .filter(|c| c != "help")
        .collect();
    commands
        .into_iter()
        .map(|c| {
            let flags = long_flags(&help(&[&c, "--help"]));
            (c, flags)
        })
        .collect()
}

/// The `--long-flags` in a text.
fn long_flags(text: &str) -> BTreeSet<String> {
    text.split(|c: char| !(c.is_ascii_alphanumeric() || c == '-'))
        .filter(|w| w.starts_with("--") && w.len() > 2 && !w.ends_with('-'))
        .map(str::to_string)
        .collect()
}

/// (file, line, subcommand, flags) of every command line the docs show: the rest of a line
/// after `rotorcrack ` or `cargo run --release -- `, up to a comment, pipe or redirection.
fn documented_command_lines() -> Vec<(String, usize, String, BTreeSet<String>)> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = vec![root.join("README.md")];
    let mut docs: Vec<_> = std::fs::read_dir(root.join("docs"))
        .expect("docs/")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "md"))
        .collect();
    docs.sort();
    files.extend(docs);
    let mut found = Vec::new();
    for file in files {
        let text = std::fs::read_to_string(&file).expect("a doc file");
        let name = file.file_name().unwrap().to_string_lossy().to_string();
        // a `\` at the end of a line continues the command
        let joined = text.replace("\\\n", " ");
        for (number, line) in joined.lines().enumerate() {
            for marker in ["cargo run --release -- ", "rotorcrack "] {
                let mut rest = line;
                while let Some(at) = rest.find(marker) {
                    let tail = &rest[at + marker.len()..];
                    let end = tail
                        .find(['`', '#', '|', '>', '<', ')'])
                        .unwrap_or(tail.len());
                    let command = &tail[..end];
                    let mut words = command.split_whitespace();
                    if let Some(sub) = words.next()
                        && sub.chars().all(|c| c.is_ascii_lowercase() || c == '-')
                        && sub.starts_with(|c: char| c.is_ascii_lowercase())
                    {
                        found.push((
                            name.clone(),
                            number + 1,
                            sub.to_string(),
                            long_flags(command),
                        ));
                    }
                    rest = &tail[end..];
                }
            }
        }
    }
    found
}

#[test]
fn every_command_line_in_the_docs_uses_existing_subcommands_and_flags() {
    let known = flags_of_subcommands();
    assert!(known.len() > 10, "subcommands: {:?}", known.keys());
    let lines = documented_command_lines();
    assert!(lines.len() > 50, "only {} command lines found", lines.len());
    let mut wrong = Vec::new();
    for (file, line, sub, flags) in &lines {
        // prose such as "rotorcrack is a toolkit" is not a command line
        let Some(accepted) = known.get(sub) else {
            if flags.is_empty() {
                continue;
            }
            wrong.push(format!("{file}:{line}: no subcommand `{sub}`"));
            continue;
        };
        for flag in flags.difference(accepted) {
            wrong.push(format!("{file}:{line}: `rotorcrack {sub}` has no {flag}"));
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}
