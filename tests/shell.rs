//! `hcs completions SHELL` and `hcs man`: written from the clap definitions, on stdout.

mod common;

use std::io::Write;
use std::process::{Command, Stdio};

fn stdout_of(args: &[&str]) -> String {
    let out = common::hcs(args);
    assert_eq!(out.status.code(), Some(0), "{args:?}");
    assert!(out.stderr.is_empty(), "{args:?}");
    String::from_utf8(out.stdout).expect("UTF-8")
}

/// Runs bash with `args` and `stdin` as its input.
fn bash(args: &[&str], stdin: &str) -> std::process::Output {
    let mut child = Command::new("bash")
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("bash runs");
    child
        .stdin
        .take()
        .unwrap()
        .write_all(stdin.as_bytes())
        .unwrap();
    child.wait_with_output().unwrap()
}

/// The bash script parses (`bash -n`), and its completion function, driven as bash drives it
/// (COMP_WORDS, COMP_CWORD, then the function with the command, the word and the one before),
/// completes `hcs ev` to `eval` and `hcs mc merge --allow` to the flag.
#[test]
fn bash_completion_parses_and_completes_subcommands() {
    let script = stdout_of(&["completions", "bash"]);
    let check = bash(&["-n"], &script);
    assert!(
        check.status.success(),
        "{}",
        String::from_utf8_lossy(&check.stderr)
    );
    let complete = |words: &[&str]| {
        let driver = format!(
            "{script}\nCOMP_WORDS=({words}); COMP_CWORD={cword}; COMP_LINE=\"{words}\"; \
             COMP_POINT=${{#COMP_LINE}}\n_hcs hcs {cur} {prev}\nprintf '%s\\n' \"${{COMPREPLY[@]}}\"\n",
            words = words.join(" "),
            cword = words.len() - 1,
            cur = words[words.len() - 1],
            prev = words[words.len() - 2],
        );
        let out = bash(&["-s"], &driver);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        String::from_utf8(out.stdout).unwrap()
    };
    assert_eq!(complete(&["hcs", "ev"]).trim(), "eval");
    assert_eq!(
        complete(&["hcs", "mc", "merge", "--allow"]).trim(),
        "--allow-mixed-builds"
    );
}

#[test]
fn every_shell_gets_a_script() {
    for (shell, mark) in [
        ("bash", "complete -F _hcs"),
        ("zsh", "#compdef hcs"),
        ("fish", "complete -c hcs"),
        ("elvish", "edit:completion:arg-completer[hcs]"),
        ("powershell", "Register-ArgumentCompleter"),
    ] {
        let script = stdout_of(&["completions", shell]);
        assert!(script.contains(mark), "{shell}: no {mark:?}");
        assert!(script.contains("eval"), "{shell}: no subcommand");
    }
    let stderr = common::usage_error(&["completions", "tcsh"]);
    assert!(stderr.contains("tcsh"), "{stderr}");
}

/// The one page documents every command `hcs --help` lists (and `hcs mc sweep`, `hcs md merge`
/// below them) in a subsection of its own, with its flags, and refers to no other page; every
/// command's `--help` ends with the exit statuses and the environment, as the page does.
#[test]
fn man_page_is_roff_and_documents_every_command() {
    let page = stdout_of(&["man"]);
    assert!(page.lines().any(|l| l.starts_with(".TH")), "{page}");
    let help = stdout_of(&["--help"]);
    let listed: Vec<&str> = help
        .lines()
        .skip_while(|l| !l.starts_with("Commands:"))
        .skip(1)
        .take_while(|l| l.starts_with("  "))
        // A command's line starts two spaces in; a wrapped description, further.
        .filter(|l| !l.starts_with("   "))
        .filter_map(|l| l.split_whitespace().next())
        .filter(|&name| name != "help")
        .collect();
    assert!(listed.len() >= 10, "{help}");
    for name in listed
        .iter()
        .copied()
        .chain(["mc sweep", "mc merge", "md merge"])
    {
        let heading = format!(".SS \"hcs {name}\"");
        let start = page
            .find(&heading)
            .unwrap_or_else(|| panic!("no {heading}"));
        let section = &page[start + heading.len()..];
        let section = &section[..section.find("\n.S").unwrap_or(section.len())];
        assert!(
            section.contains("help"),
            "{name}: no options in its subsection"
        );
        // Each command's own --help ends as `hcs --help` does.
        let args: Vec<&str> = name.split(' ').chain(["--help"]).collect();
        let own = stdout_of(&args);
        assert!(
            own.contains("Exit status:") && own.contains("Environment:"),
            "hcs {name} --help: no exit statuses or environment"
        );
    }
    assert!(
        page.contains("\\-\\-collisions"),
        "hcs md's flags are on the page"
    );
    // The exit statuses and the environment, as `hcs --help` ends with them.
    for (section, heading) in [
        (".SH EXIT STATUS", "Exit status:"),
        (".SH ENVIRONMENT", "Environment:"),
    ] {
        assert!(
            page.contains(section) && help.contains(heading),
            "{section}"
        );
    }
    for name in ["NO_COLOR", "XDG_CONFIG_HOME", "RAYON_NUM_THREADS", "130"] {
        assert!(page.contains(name) && help.contains(name), "{name}");
    }
    assert!(
        !page.contains("(1)"),
        "a page that refers to another: {:?}",
        page.lines().find(|l| l.contains("(1)"))
    );
}
