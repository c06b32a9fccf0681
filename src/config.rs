//! Saved settings: the last parameters, lock, theme and marker, in `<config dir>/config.toml`.
//!
//! The config directory is `$XDG_CONFIG_HOME/hcs` when XDG_CONFIG_HOME is set (on every
//! platform), otherwise the platform's directory from the `directories` crate
//! (`~/.config/hcs` on Linux, `~/Library/Application Support/hcs` on macOS,
//! `%APPDATA%\hcs\config` on Windows). User themes live in its `themes/` subdirectory.
//!
//! A user's file is never lost or silently overwritten: an unreadable or invalid file is moved
//! aside to the first free `config.toml.bak`, `config.toml.bak.1`, … and reported; a file that
//! changed on disk while the dashboard ran is left alone (and that is reported); writes go to a
//! temporary file in the same directory that is then renamed over the old one, so a crash
//! leaves either the old or the new file, never half of one.

use crate::dashboard::{Lock, MarkerKind};
use hcs_model::params::{Params, XI_MAX};
use serde::{Deserialize, Serialize};
use std::io::Write;
use std::path::{Path, PathBuf};

/// What is saved between runs. Every field is optional so that an older or hand-written file
/// with fewer keys still loads.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Settings {
    pub xi: Option<f64>,
    pub h: Option<f64>,
    pub alpha: Option<f64>,
    pub phi0: Option<f64>,
    pub lock: Option<Lock>,
    pub theme: Option<String>,
    pub marker: Option<MarkerKind>,
    pub inverse_tau: Option<bool>,
}

impl Settings {
    /// Checks the saved numbers against the model's domain (ξ* ∈ [0, 10⁶], h ∈ [0, 1),
    /// α ∈ [0, 1], φ0 ∈ (0, 10³]).
    fn check(&self) -> Result<(), String> {
        if let (Some(xi), Some(h)) = (self.xi, self.h) {
            Params::new(xi, h).map_err(|e| e.to_string())?;
        }
        let bad = |name: &str, v: f64, ok: bool| {
            (!(v.is_finite() && ok)).then(|| format!("{name} = {v} is out of range"))
        };
        let checks = [
            self.xi
                .and_then(|v| bad("xi", v, (0.0..=XI_MAX).contains(&v))),
            self.h.and_then(|v| bad("h", v, (0.0..1.0).contains(&v))),
            self.alpha
                .and_then(|v| bad("alpha", v, (0.0..=1.0).contains(&v))),
            self.phi0.and_then(|v| bad("phi0", v, v > 0.0 && v <= 1e3)),
        ];
        checks.into_iter().flatten().next().map_or(Ok(()), Err)
    }
}

/// The config directory: `$XDG_CONFIG_HOME/hcs` if XDG_CONFIG_HOME is set to an absolute path,
/// else the platform directory; `None` when neither is known (no home directory).
pub fn config_dir() -> Option<PathBuf> {
    if let Some(x) = std::env::var_os("XDG_CONFIG_HOME").map(PathBuf::from)
        && x.is_absolute()
    {
        return Some(x.join("hcs"));
    }
    directories::ProjectDirs::from("", "", "hcs").map(|d| d.config_dir().to_path_buf())
}

/// Where the settings live and what was read at start, so that saving can tell whether the
/// file changed underneath us.
#[derive(Debug, Clone)]
pub struct Store {
    pub path: PathBuf,
    /// The file's text when loaded (`None`: there was no file).
    loaded: Option<String>,
    /// False when the file could not be moved aside: then nothing is ever written.
    writable: bool,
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
        .find(|p| !p.exists())
        .expect("an unbounded sequence of names has a free one")
}

impl Store {
    /// Reads and checks the settings at `path`: `Ok(None)` when there is no file, the
    /// settings and the text read otherwise.
    fn read(path: &Path) -> Result<Option<(Settings, String)>, String> {
        let text = match std::fs::read_to_string(path) {
            Ok(t) => t,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
            Err(e) => return Err(format!("unreadable ({e})")),
        };
        let settings = toml::from_str::<Settings>(&text)
            .map_err(|e| {
                let line = e.span().map(|s| 1 + text[..s.start].matches('\n').count());
                match line {
                    Some(l) => format!("invalid (line {l}: {})", e.message()),
                    None => format!("invalid ({})", e.message()),
                }
            })
            .and_then(|s| s.check().map(|()| s).map_err(|e| format!("invalid ({e})")))?;
        Ok(Some((settings, text)))
    }

    /// The settings at `path` without touching the file (for `hcs snapshot`): defaults and a
    /// message when it is bad.
    pub fn peek(path: &Path) -> (Settings, Option<String>) {
        match Self::read(path) {
            Ok(s) => (s.map(|s| s.0).unwrap_or_default(), None),
            Err(why) => (
                Settings::default(),
                Some(format!(
                    "config {} was {why}; using defaults",
                    path.display()
                )),
            ),
        }
    }

    /// Loads the settings at `path`. Returns the settings (defaults when the file is absent or
    /// bad), the store to save through, and a message to show when something was wrong (a bad
    /// file is moved aside first).
    pub fn load(path: PathBuf) -> (Settings, Self, Option<String>) {
        match Self::read(&path) {
            Ok(found) => {
                let (settings, loaded) =
                    found.map_or((Settings::default(), None), |(s, t)| (s, Some(t)));
                let store = Self {
                    path,
                    loaded,
                    writable: true,
                };
                (settings, store, None)
            }
            Err(why) => Self::set_aside(path, &why),
        }
    }

    fn set_aside(path: PathBuf, why: &str) -> (Settings, Self, Option<String>) {
        let bak = free_backup(&path);
        let (writable, msg) = match std::fs::rename(&path, &bak) {
            Ok(()) => (
                true,
                format!(
                    "config {} was {why}; moved to {}; using defaults",
                    path.display(),
                    bak.display()
                ),
            ),
            Err(e) => (
                false,
                format!(
                    "config {} was {why} and could not be moved aside ({e}); using defaults, not saving",
                    path.display()
                ),
            ),
        };
        let store = Self {
            path,
            loaded: None,
            writable,
        };
        (Settings::default(), store, Some(msg))
    }

    /// Writes `settings` atomically (temporary file in the same directory, then rename).
    ///
    /// # Errors
    /// A message when the store is not writable, when the file changed on disk since it was
    /// loaded (it is then left as it is), or on an I/O error (the old file is then intact).
    pub fn save(&self, settings: &Settings) -> Result<(), String> {
        if !self.writable {
            return Err(format!("not saving over {}", self.path.display()));
        }
        let now = std::fs::read_to_string(&self.path).ok();
        if now != self.loaded {
            return Err(format!(
                "{} changed on disk while hcs ran; left it as it is (settings not saved)",
                self.path.display()
            ));
        }
        let text = format!(
            "# hcs dashboard settings, written on exit (safe to edit while hcs is not running)\n{}",
            toml::to_string(settings).map_err(|e| e.to_string())?
        );
        let dir = self.path.parent().unwrap_or(Path::new("."));
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        let tmp = dir.join(format!(".config.toml.{}.tmp", std::process::id()));
        let write = || -> std::io::Result<()> {
            let mut f = std::fs::File::create(&tmp)?;
            f.write_all(text.as_bytes())?;
            f.sync_all()?;
            std::fs::rename(&tmp, &self.path)
        };
        write().map_err(|e| {
            let _ = std::fs::remove_file(&tmp);
            format!("saving {}: {e}", self.path.display())
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("hcs-config-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d.join("config.toml")
    }

    #[test]
    fn round_trip_is_atomic_and_exact() {
        let p = scratch("rt");
        let (s, store, msg) = Store::load(p.clone());
        assert_eq!((s, msg), (Settings::default(), None));
        let s = Settings {
            xi: Some(0.9),
            h: Some(1e-3),
            lock: Some(Lock::Alpha),
            marker: Some(MarkerKind::Ascii),
            ..Default::default()
        };
        store.save(&s).unwrap();
        let (back, _, msg) = Store::load(p.clone());
        assert_eq!((back, msg), (s, None));
        let leftovers = std::fs::read_dir(p.parent().unwrap()).unwrap().count();
        assert_eq!(leftovers, 1, "no temporary file left behind");
    }

    #[test]
    fn invalid_files_are_moved_aside_never_lost() {
        let p = scratch("bad");
        std::fs::write(&p, "xi = 0.9\nh = \"oops\"\n").unwrap();
        std::fs::write(p.with_extension("toml.bak"), "older backup").unwrap();
        let (s, store, msg) = Store::load(p.clone());
        assert_eq!(s, Settings::default());
        let msg = msg.unwrap();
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
        store.save(&Settings::default()).unwrap();
        std::fs::write(&p, "xi = 5.0\nh = 2.0\n").unwrap();
        let (_, _, msg) = Store::load(p.clone());
        assert!(msg.unwrap().contains("h must be"));
    }

    #[test]
    fn a_file_changed_during_the_run_is_not_overwritten() {
        let p = scratch("race");
        std::fs::write(&p, "xi = 0.5\n").unwrap();
        let (_, store, _) = Store::load(p.clone());
        std::fs::write(&p, "xi = 0.7\n").unwrap();
        assert!(store.save(&Settings::default()).is_err());
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "xi = 0.7\n");
    }
}
