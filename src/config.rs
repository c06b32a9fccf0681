//! Saved settings: the last parameters, lock, theme and marker, in `<config dir>/config.toml`.
//!
//! The config directory is `$XDG_CONFIG_HOME/hcs` when XDG_CONFIG_HOME is set (on every
//! platform), otherwise the platform's directory from the `directories` crate
//! (`~/.config/hcs` on Linux, `~/Library/Application Support/hcs` on macOS,
//! `%APPDATA%\hcs\config` on Windows). User themes live in its `themes/` subdirectory.
//!
//! A user's file is never lost, replaced or half-written:
//! - the file is read only if it is a regular file of at most [`TEXT_CAP`] bytes (a FIFO or a
//!   device never blocks start-up); `--config /dev/null` reads nothing and saves nothing;
//! - a `--config` path that exists and is not an hcs settings file (not a regular file, not
//!   TOML, or values out of range) is refused with exit 2, untouched; the default
//!   `config.toml`, when invalid, is moved aside to the first free `config.toml.bak`,
//!   `config.toml.bak.1`, … and reported (a symlink or non-regular file there is left alone
//!   and nothing is saved);
//! - keys this version does not know (a newer version's) are reported once, ignored, and kept
//!   in the file when it is saved;
//! - a file that changed on disk while the dashboard ran is left alone (and that is reported);
//! - saving goes through [`crate::files::replace`]: atomically, through a symlink to its
//!   target, never over anything that is not a regular file.

use crate::dashboard::control::Control;
use crate::files::{ReadError, TEXT_CAP, read_regular};
use crate::term::MarkerKind;
use hcs_model::params::{ParamError, Params, show};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Which of ξ* and α stays fixed when h moves (a saved setting; the dashboard couples the
/// sliders by it).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Lock {
    #[default]
    Xi,
    Alpha,
}

/// What is saved between runs. Every field is optional so that an older or hand-written file
/// with fewer keys still loads; other keys are ignored (see [`Store`]).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub(crate) struct Settings {
    pub(crate) xi: Option<f64>,
    pub(crate) h: Option<f64>,
    pub(crate) alpha: Option<f64>,
    pub(crate) phi0: Option<f64>,
    pub(crate) lock: Option<Lock>,
    pub(crate) theme: Option<String>,
    pub(crate) marker: Option<MarkerKind>,
    pub(crate) inverse_tau: Option<bool>,
}

/// The keys of [`Settings`] that are not a control's (a control's is its
/// [`Spec::key`](crate::dashboard::control::Spec::key)), as written in the file.
const OTHER_KEYS: [&str; 4] = ["lock", "theme", "marker", "inverse_tau"];

/// Whether `key` is one of the keys of [`Settings`].
fn known(key: &str) -> bool {
    OTHER_KEYS.contains(&key) || Control::of_key(key).is_some()
}

impl Settings {
    /// The saved value of `control`.
    pub(crate) fn value(&self, control: Control) -> Option<f64> {
        match control {
            Control::Xi => self.xi,
            Control::H => self.h,
            Control::Alpha => self.alpha,
            Control::Phi0 => self.phi0,
        }
    }

    /// Checks each saved number against its control's domain (the values the dashboard can
    /// be set to).
    fn check(&self) -> Result<(), String> {
        for c in Control::ALL {
            let d = c.spec().domain;
            match self.value(c) {
                Some(v) if !d.contains(v) => {
                    return Err(format!(
                        "{} must be in {}, got {}",
                        c.spec().key,
                        d.interval(),
                        show(v)
                    ));
                }
                // The model refuses a subnormal h inside the domain ([`Params::new`]).
                Some(v) if c == Control::H => {
                    if let Err(ParamError::OutOfRange { allowed, .. }) = Params::new(0.0, v) {
                        return Err(format!("h must be {allowed}, got {}", show(v)));
                    }
                }
                _ => {}
            }
        }
        Ok(())
    }
}

/// The config directory: `$XDG_CONFIG_HOME/hcs` if XDG_CONFIG_HOME is set to an absolute path,
/// else the platform directory; `None` when neither is known (no home directory).
pub(crate) fn config_dir() -> Option<PathBuf> {
    if let Some(x) = std::env::var_os("XDG_CONFIG_HOME").map(PathBuf::from)
        && x.is_absolute()
    {
        return Some(x.join("hcs"));
    }
    directories::ProjectDirs::from("", "", "hcs").map(|d| d.config_dir().to_path_buf())
}

/// Where the settings come from: `--config PATH` (refused when not a settings file) or the
/// default `<config dir>/config.toml` (an invalid one is moved aside).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Origin {
    Flag,
    Default,
}

/// The settings read at start, the store to save them through (`None`: nothing is saved) and
/// the warnings to show.
#[derive(Debug)]
pub(crate) struct Opened {
    pub(crate) settings: Settings,
    pub(crate) store: Option<Store>,
    pub(crate) warnings: Vec<String>,
}

/// Where the settings live and what was read at start, so that saving can tell whether the
/// file changed underneath us, and keep the keys this version does not know.
#[derive(Debug, Clone)]
pub(crate) struct Store {
    pub(crate) path: PathBuf,
    /// The file's text when loaded (`None`: there was no file).
    loaded: Option<String>,
    /// The keys of the file not of [`Settings`], written back on save.
    unknown: toml::Table,
}

/// The first `path.bak`, `path.bak.1`, … that does not exist.
fn free_backup(path: &Path) -> PathBuf {
    let base = path.as_os_str().to_owned();
    (0..)
        .map(|i| {
            let mut p = base.clone();
            p.push(if i == 0 {
                ".bak".to_string()
            } else {
                format!(".bak.{i}")
            });
            PathBuf::from(p)
        })
        .find(|p| std::fs::symlink_metadata(p).is_err())
        .expect("an unbounded sequence of names has a free one")
}

/// True for `/dev/null` under any name (a symlink to it included).
fn is_dev_null(path: &Path) -> bool {
    std::fs::canonicalize(path).is_ok_and(|p| p == Path::new("/dev/null"))
}

/// The first few keys of `table`, each cut to 40 characters, for a message.
fn shown_keys(table: &toml::Table) -> String {
    let mut keys: Vec<String> = table
        .keys()
        .take(5)
        .map(|k| match k.char_indices().nth(40) {
            Some((i, _)) => format!("{:?}…", &k[..i]),
            None => format!("{k:?}"),
        })
        .collect();
    if table.len() > 5 {
        keys.push(format!("… ({} in all)", table.len()));
    }
    keys.join(", ")
}

/// `text` is TOML without a single key: empty, blank or comments only.
fn has_no_key(text: &str) -> bool {
    toml::from_str::<toml::Table>(text).is_ok_and(|t| t.is_empty())
}

/// The settings in `text` and the keys not of [`Settings`] (with their values).
fn parse(text: &str) -> Result<(Settings, toml::Table), String> {
    let at = |e: toml::de::Error| {
        let line = e.span().map(|s| 1 + text[..s.start].matches('\n').count());
        match line {
            Some(l) => format!("line {l}: {}", e.message()),
            None => e.message().to_string(),
        }
    };
    let mut table: toml::Table = toml::from_str(text).map_err(at)?;
    let keys = table.len();
    table.retain(|k, _| !known(k));
    // Keys, but none of ours: another program's TOML (a Cargo.toml), not settings to take over.
    if keys > 0 && table.len() == keys {
        return Err(format!("no hcs setting in it, only {}", shown_keys(&table)));
    }
    let settings: Settings = toml::from_str(text).map_err(at)?;
    settings.check()?;
    Ok((settings, table))
}

impl Store {
    /// Reads the settings at `path`. With `set_aside` (the dashboard), an invalid default file
    /// is moved aside; without (a snapshot), nothing is ever moved.
    ///
    /// # Errors
    /// For [`Origin::Flag`] only: a message naming `--config` when the path exists and is not
    /// an hcs settings file.
    pub(crate) fn open(path: PathBuf, origin: Origin, set_aside: bool) -> Result<Opened, String> {
        let shown = path.display().to_string();
        let nothing = |warnings: Vec<String>| Opened {
            settings: Settings::default(),
            store: None,
            warnings,
        };
        if origin == Origin::Flag && is_dev_null(&path) {
            return Ok(nothing(Vec::new()));
        }
        let why = match read_regular(&path, TEXT_CAP) {
            Err(ReadError::NotFound) => {
                let store = Self {
                    path,
                    loaded: None,
                    unknown: toml::Table::new(),
                };
                return Ok(Opened {
                    settings: Settings::default(),
                    store: Some(store),
                    warnings: Vec::new(),
                });
            }
            Err(ReadError::Refused(why)) => why,
            // A file named by the flag that holds no key (empty, or comments) could be anything
            // the user made; only hcs's own default path is taken as a fresh settings file.
            Ok(text) if origin == Origin::Flag && has_no_key(&text) => {
                "a file with no setting in it".to_string()
            }
            Ok(text) => match parse(&text) {
                Ok((settings, unknown)) => {
                    let mut warnings = Vec::new();
                    if !unknown.is_empty() {
                        warnings.push(format!(
                            "config {shown}: ignored unknown keys {} (from a newer hcs?); they \
                             are kept in the file",
                            shown_keys(&unknown)
                        ));
                    }
                    let store = Self {
                        path,
                        loaded: Some(text),
                        unknown,
                    };
                    return Ok(Opened {
                        settings,
                        store: Some(store),
                        warnings,
                    });
                }
                Err(e) => format!("not an hcs settings file ({e})"),
            },
        };
        if origin == Origin::Flag {
            return Err(format!(
                "--config: {shown} is {why}; give a settings file, a new path, or /dev/null"
            ));
        }
        let regular = std::fs::symlink_metadata(&path).is_ok_and(|m| m.is_file());
        if !set_aside || !regular {
            return Ok(nothing(vec![format!(
                "config {shown} is {why}; using defaults, not saving"
            )]));
        }
        let bak = free_backup(&path);
        let (store, msg) = match std::fs::rename(&path, &bak) {
            Ok(()) => (
                Some(Self {
                    path,
                    loaded: None,
                    unknown: toml::Table::new(),
                }),
                format!(
                    "config {shown} was {why}; moved to {}; using defaults",
                    bak.display()
                ),
            ),
            Err(e) => (
                None,
                format!(
                    "config {shown} was {why} and could not be moved aside ({e}); using \
                     defaults, not saving"
                ),
            ),
        };
        Ok(Opened {
            settings: Settings::default(),
            store,
            warnings: vec![msg],
        })
    }

    /// Writes `settings` (and the unknown keys read at start) with [`crate::files::replace`].
    ///
    /// # Errors
    /// A message when the file changed on disk since it was loaded (it is then left as it is),
    /// when the path is not a regular file (or a symlink to one), or on an I/O error (the old
    /// file is then intact).
    pub fn save(&self, settings: &Settings) -> Result<(), String> {
        let now = read_regular(&self.path, TEXT_CAP).ok();
        if now != self.loaded {
            return Err(format!(
                "{} changed on disk while hcs ran; left it as it is (settings not saved)",
                self.path.display()
            ));
        }
        let mut table = toml::Table::try_from(settings).map_err(|e| e.to_string())?;
        table.extend(self.unknown.clone());
        let text = format!(
            "# hcs dashboard settings, written on exit (safe to edit while hcs is not running)\n{}",
            toml::to_string(&table).map_err(|e| e.to_string())?
        );
        if let Some(dir) = self.path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        }
        crate::files::replace(&self.path, text.as_bytes())
            .map_err(|e| format!("saving {}: {e}", self.path.display()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::os::unix::fs::FileTypeExt;

    fn scratch(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("hcs-config-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d.join("config.toml")
    }

    fn open(p: &Path, origin: Origin) -> Opened {
        Store::open(p.to_path_buf(), origin, true).unwrap()
    }

    fn entries(d: &Path) -> usize {
        std::fs::read_dir(d).unwrap().count()
    }

    #[test]
    fn keys_are_the_fields() {
        let all = Settings {
            xi: Some(1.0),
            h: Some(0.1),
            alpha: Some(0.5),
            phi0: Some(1.0),
            lock: Some(Lock::Xi),
            theme: Some("light".into()),
            marker: Some(MarkerKind::Dot),
            inverse_tau: Some(true),
        };
        let table = toml::Table::try_from(&all).unwrap();
        let mut keys: Vec<&str> = table.keys().map(|k| &**k).collect();
        let mut want: Vec<&str> = Control::ALL.iter().map(|c| c.spec().key).collect();
        want.extend(OTHER_KEYS);
        keys.sort_unstable();
        want.sort_unstable();
        assert_eq!(keys, want);
        assert!(keys.iter().all(|k| known(k)) && !known("sparkle"));
    }

    /// A saved value is accepted exactly when the control can be set to it.
    #[test]
    fn saved_numbers_are_checked_against_the_controls() {
        for c in Control::ALL {
            let d = c.spec().domain;
            let key = c.spec().key;
            assert!(parse(&format!("{key} = {:e}", d.min)).is_ok(), "{key}");
            let below = parse(&format!("{key} = {:e}", d.min - 1e-5)).unwrap_err();
            assert!(below.starts_with(&format!("{key} must be in [")), "{below}");
            assert_eq!(
                parse(&format!("{key} = {:e}", d.max)).is_ok(),
                !d.max_open,
                "{key}"
            );
            assert_eq!(c.validate(&format!("{:e}", d.max)).is_ok(), !d.max_open);
        }
        assert_eq!(
            parse("phi0 = 5e-5").unwrap_err(),
            "phi0 must be in [1e-4, 1e3], got 5e-5"
        );
    }

    #[test]
    fn round_trip_is_atomic_and_exact() {
        let p = scratch("rt");
        let o = open(&p, Origin::Default);
        assert_eq!((&o.settings, o.warnings.len()), (&Settings::default(), 0));
        let s = Settings {
            xi: Some(0.9),
            h: Some(1e-3),
            lock: Some(Lock::Alpha),
            marker: Some(MarkerKind::Ascii),
            ..Default::default()
        };
        o.store.unwrap().save(&s).unwrap();
        let back = open(&p, Origin::Flag);
        assert_eq!((back.settings, back.warnings.len()), (s, 0));
        assert_eq!(
            entries(p.parent().unwrap()),
            1,
            "no temporary file left behind"
        );
    }

    #[test]
    fn an_invalid_default_file_is_moved_aside_never_lost() {
        let p = scratch("bad");
        std::fs::write(&p, "xi = 0.9\nh = \"oops\"\n").unwrap();
        std::fs::write(p.with_extension("toml.bak"), "older backup").unwrap();
        let o = open(&p, Origin::Default);
        assert_eq!(o.settings, Settings::default());
        let msg = &o.warnings[0];
        assert!(
            msg.contains("line 2") && msg.contains("config.toml.bak.1"),
            "{msg}"
        );
        let moved = std::fs::read_to_string(p.with_extension("toml.bak.1")).unwrap();
        assert_eq!(moved, "xi = 0.9\nh = \"oops\"\n");
        assert_eq!(
            std::fs::read_to_string(p.with_extension("toml.bak")).unwrap(),
            "older backup"
        );
        o.store.unwrap().save(&Settings::default()).unwrap();
        std::fs::write(&p, "xi = 5.0\nh = 2.0\n").unwrap();
        assert!(open(&p, Origin::Default).warnings[0].contains("h must be"));
    }

    /// `--config` naming something that is not a settings file: refused, and left as it was.
    #[test]
    fn a_config_flag_that_is_not_a_settings_file_is_refused_untouched() {
        let p = scratch("flag");
        let d = p.parent().unwrap();
        let script = d.join("script.sh");
        std::fs::write(&script, "#!/bin/sh\nrm -rf \"$HOME/x\"\n").unwrap();
        let sub = d.join("somedir");
        std::fs::create_dir(&sub).unwrap();
        let fifo = d.join("fifo");
        let fifo_made = std::process::Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .is_ok_and(|s| s.success());
        let mut cases = vec![
            (script.clone(), "not an hcs settings file"),
            (sub.clone(), "a directory"),
            (PathBuf::from("/dev/zero"), "a device"),
        ];
        if fifo_made {
            cases.push((fifo.clone(), "a FIFO"));
        }
        for (path, why) in cases {
            let e = Store::open(path.clone(), Origin::Flag, true).unwrap_err();
            assert!(e.starts_with("--config: ") && e.contains(why), "{e}");
        }
        assert_eq!(
            std::fs::read_to_string(&script).unwrap(),
            "#!/bin/sh\nrm -rf \"$HOME/x\"\n"
        );
        assert!(sub.is_dir());
        assert_eq!(
            entries(d),
            2 + usize::from(fifo_made),
            "nothing moved aside"
        );
    }

    #[test]
    fn dev_null_reads_nothing_and_saves_nothing() {
        let o = open(Path::new("/dev/null"), Origin::Flag);
        assert!(o.store.is_none() && o.warnings.is_empty());
        assert_eq!(o.settings, Settings::default());
        assert!(
            std::fs::metadata("/dev/null")
                .unwrap()
                .file_type()
                .is_char_device()
        );
    }

    #[test]
    fn a_symlinked_file_is_written_through() {
        let p = scratch("link");
        let d = p.parent().unwrap();
        let real = d.join("dotfiles-config.toml");
        std::fs::write(&real, "xi = 0.5\n").unwrap();
        std::os::unix::fs::symlink(&real, &p).unwrap();
        let o = open(&p, Origin::Default);
        assert_eq!(o.settings.xi, Some(0.5));
        let saved = Settings {
            xi: Some(0.7),
            ..Default::default()
        };
        o.store.unwrap().save(&saved).unwrap();
        assert!(
            std::fs::symlink_metadata(&p)
                .unwrap()
                .file_type()
                .is_symlink()
        );
        assert!(std::fs::read_to_string(&real).unwrap().contains("xi = 0.7"));
        assert_eq!(entries(d), 2);
    }

    /// A newer version's key: reported, ignored, the rest kept, and still there after a save.
    #[test]
    fn unknown_keys_are_reported_ignored_and_kept() {
        let p = scratch("unknown");
        std::fs::write(&p, "xi = 0.5\nsparkle = true\nh = 0.25\n").unwrap();
        let o = open(&p, Origin::Flag);
        assert_eq!((o.settings.xi, o.settings.h), (Some(0.5), Some(0.25)));
        assert_eq!(o.warnings.len(), 1);
        assert!(o.warnings[0].contains("\"sparkle\""), "{:?}", o.warnings);
        o.store.unwrap().save(&o.settings).unwrap();
        let text = std::fs::read_to_string(&p).unwrap();
        assert!(
            text.contains("sparkle = true") && text.contains("xi = 0.5"),
            "{text}"
        );
    }

    /// Another program's TOML (keys, none of them ours) given as `--config` is refused, not
    /// taken over, and so is a file with no key at all (empty, or comments), which only at
    /// the default path is a fresh settings file.
    #[test]
    fn a_toml_file_of_another_program_is_refused() {
        let p = scratch("cargo");
        let cargo = "[package]\nname = \"x\"\n\n[dependencies]\nserde = \"1\"\n";
        std::fs::write(&p, cargo).unwrap();
        let e = Store::open(p.clone(), Origin::Flag, true).err().unwrap();
        assert!(
            e.starts_with("--config:") && e.contains("no hcs setting"),
            "{e}"
        );
        assert_eq!(
            std::fs::read_to_string(&p).unwrap(),
            cargo,
            "left as it was"
        );
        for blank in ["", "\n", "# my notes\n"] {
            std::fs::write(&p, blank).unwrap();
            let e = Store::open(p.clone(), Origin::Flag, true).err().unwrap();
            assert!(e.contains("no setting in it"), "{blank:?}: {e}");
            assert_eq!(
                std::fs::read_to_string(&p).unwrap(),
                blank,
                "left as it was"
            );
            let fresh = Store::open(p.clone(), Origin::Default, true).unwrap();
            assert!(
                fresh.store.is_some() && fresh.warnings.is_empty(),
                "{blank:?}"
            );
        }
    }

    #[test]
    fn a_file_changed_during_the_run_is_not_overwritten() {
        let p = scratch("race");
        std::fs::write(&p, "xi = 0.5\n").unwrap();
        let store = open(&p, Origin::Default).store.unwrap();
        std::fs::write(&p, "xi = 0.7\n").unwrap();
        assert!(store.save(&Settings::default()).is_err());
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "xi = 0.7\n");
    }
}
