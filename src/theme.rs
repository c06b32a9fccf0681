//! Colour themes: TOML files naming a colour for each role of the dashboard.
//!
//! A theme file has an optional `name`, an optional `base` (the theme it starts from, `default`
//! unless given) and a `[colors]` table mapping a role (its name in [`ROLES`]) to a colour: a name
//! (`red`, `light-blue`, `dark-gray`, `reset`), an ANSI index (`0`–`255`) or `#rrggbb`. Roles a
//! file does not name keep the base theme's colour, so a user theme may override any subset.
//!
//! The four shipped themes live in `themes/*.toml` and are embedded with `include_str!`. The
//! default theme uses only the 16 ANSI colours, so it reads the same on any terminal palette.
//! User themes are `<config dir>/themes/NAME.toml`. A theme that fails to parse yields a
//! [`ThemeError`] naming the file and the line; callers report it and fall back to the default.

use crate::files::{ReadError, TEXT_CAP, read_regular};
use ratatui::style::{Color, Modifier, Style};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::fmt;
use std::path::{Path, PathBuf};

/// The shipped themes, in the order `t` cycles through them: (name, TOML text).
pub const BUILTIN: [(&str, &str); 4] = [
    ("default", include_str!("../themes/default.toml")),
    ("light", include_str!("../themes/light.toml")),
    (
        "high-contrast",
        include_str!("../themes/high-contrast.toml"),
    ),
    ("monochrome", include_str!("../themes/monochrome.toml")),
];

/// The theme name that stands for `light` on a light terminal background and `default` on a
/// dark one (see [`crate::background`]); the default choice.
pub(crate) const AUTO: &str = "auto";

/// A colour role of a theme: what a colour paints. Its name in a theme file is its entry in [`ROLES`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Role {
    Background,
    Text,
    Muted,
    Border,
    Title,
    Focus,
    Slider,
    Track,
    Lock,
    Curve,
    Curve2,
    Asymptote,
    Marker,
    Warning,
    Ok,
}

/// Every role, with its name in theme files and what it paints: the one place the TOML names
/// map onto [`Role`] (in the order of the enum).
pub(crate) const ROLES: [(Role, &str, &str); 15] = [
    (
        Role::Background,
        "background",
        "the background of every panel",
    ),
    (Role::Text, "text", "ordinary text and values"),
    (Role::Muted, "muted", "labels, axis ticks and hints"),
    (Role::Border, "border", "panel borders"),
    (Role::Title, "title", "panel titles"),
    (Role::Focus, "focus", "the selected control and its border"),
    (Role::Slider, "slider", "the filled part of a slider"),
    (Role::Track, "track", "the empty part of a slider"),
    (Role::Lock, "lock", "the lock mark"),
    (Role::Curve, "curve", "the main curve of a chart"),
    (
        Role::Curve2,
        "curve2",
        "the second curve of a chart (1/τ*, D*)",
    ),
    (
        Role::Asymptote,
        "asymptote",
        "dashed asymptotes and comparison lines",
    ),
    (
        Role::Marker,
        "marker",
        "the marker at the current parameters",
    ),
    (
        Role::Warning,
        "warning",
        "refusals and notices (α unreachable, bad input)",
    ),
    (Role::Ok, "ok", "confirmations"),
];

impl Role {
    #[cfg(test)]
    /// The role's name in theme files.
    pub(crate) fn name(self) -> &'static str {
        ROLES[self as usize].1
    }

    /// The role a theme file's key names.
    pub(crate) fn from_name(name: &str) -> Option<Role> {
        ROLES.iter().find(|(_, n, _)| *n == name).map(|r| r.0)
    }
}

/// A resolved theme: one colour per role.
#[derive(Debug, Clone, PartialEq)]
pub struct Theme {
    pub name: String,
    colors: [Color; ROLES.len()],
}

/// Why a theme could not be loaded: the file (or builtin name), the 1-based line, and the reason.
#[derive(Debug, Clone, PartialEq)]
pub struct ThemeError {
    pub(crate) file: String,
    pub(crate) line: Option<usize>,
    pub(crate) reason: String,
}

impl fmt::Display for ThemeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(line) => write!(f, "theme {}:{line}: {}", self.file, self.reason),
            None => write!(f, "theme {}: {}", self.file, self.reason),
        }
    }
}

impl std::error::Error for ThemeError {}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ThemeFile {
    name: Option<String>,
    base: Option<toml::Spanned<String>>,
    #[serde(default)]
    colors: BTreeMap<toml::Spanned<String>, toml::Spanned<String>>,
}

/// The 1-based line of byte `offset` in `text`.
fn line_of(text: &str, offset: usize) -> usize {
    1 + text.as_bytes()[..offset.min(text.len())]
        .iter()
        .filter(|&&b| b == b'\n')
        .count()
}

/// Checks that `name` names a theme, not a path: not empty, no '/', '\\' or "..", no leading
/// '.'.
///
/// # Errors
/// The reason, for a message.
pub(crate) fn check_name(name: &str) -> Result<(), String> {
    if name.is_empty()
        || name.contains(['/', '\\', '\0'])
        || name.contains("..")
        || name.starts_with('.')
    {
        Err(
            "not a theme name (a builtin, or the file stem NAME of a user theme \
             CONFIG_DIR/themes/NAME.toml: no '/', '\\', '..' or leading '.')"
                .into(),
        )
    } else {
        Ok(())
    }
}

impl Theme {
    /// The built-in default theme (dark, 16 ANSI colours).
    pub fn builtin_default() -> Self {
        Self::parse("default", BUILTIN[0].1, None)
            .expect("the embedded default theme is valid (checked by a unit test)")
    }

    /// Parses theme TOML `text` from `file` (used in messages). `base` is the theme missing roles
    /// come from when the file names no `base`; `None` means the builtin default (and, for the
    /// default itself, that every role must be given).
    ///
    /// # Errors
    /// A [`ThemeError`] with the line of the offending key or value: TOML syntax, an unknown key
    /// or role, a colour that does not parse, an unknown base, or (default theme only) a missing role.
    pub fn parse(file: &str, text: &str, base: Option<&Theme>) -> Result<Self, ThemeError> {
        let err = |span: Option<std::ops::Range<usize>>, reason: String| ThemeError {
            file: file.to_string(),
            line: span.map(|s| line_of(text, s.start)),
            reason,
        };
        let parsed: ThemeFile =
            toml::from_str(text).map_err(|e| err(e.span(), e.message().to_string()))?;
        let start = match (&parsed.base, base) {
            (Some(b), _) => match BUILTIN.iter().find(|(n, _)| *n == b.get_ref()) {
                Some((n, t)) if *n != file => Some(Self::parse(n, t, None)?),
                _ => {
                    return Err(err(
                        Some(b.span()),
                        format!("unknown base theme {:?} (use a builtin name)", b.get_ref()),
                    ));
                }
            },
            (None, Some(b)) => Some(b.clone()),
            (None, None) if file == "default" => None,
            (None, None) => Some(Self::builtin_default()),
        };
        let mut colors: [Option<Color>; ROLES.len()] = start
            .as_ref()
            .map_or([None; ROLES.len()], |s| s.colors.map(Some));
        for (role, value) in &parsed.colors {
            let Some(i) = Role::from_name(role.get_ref()).map(|r| r as usize) else {
                return Err(err(
                    Some(role.span()),
                    format!("unknown colour role {:?}", role.get_ref()),
                ));
            };
            let color: Color = value.get_ref().parse().map_err(|_| {
                err(
                    Some(value.span()),
                    format!(
                        "{:?} is not a colour (a name such as light-blue, 0-255, or #rrggbb)",
                        value.get_ref()
                    ),
                )
            })?;
            colors[i] = Some(color);
        }
        let mut resolved = [Color::Reset; ROLES.len()];
        for (i, c) in colors.iter().enumerate() {
            resolved[i] = c.ok_or_else(|| err(None, format!("missing role {:?}", ROLES[i].1)))?;
        }
        Ok(Self {
            name: parsed.name.unwrap_or_else(|| file.to_string()),
            colors: resolved,
        })
    }

    /// Loads the theme called `name`: a user file `<themes_dir>/NAME.toml` if there is one
    /// (a regular file of at most [`TEXT_CAP`] bytes; the theme is then called by its file
    /// stem, whatever its `name` key says), else the builtin of that name.
    ///
    /// # Errors
    /// A [`ThemeError`] if `name` is path-like ([`check_name`], refused before any file is
    /// touched), the user file cannot be read or parsed, or no theme has that name.
    pub(crate) fn load(name: &str, themes_dir: Option<&Path>) -> Result<Self, ThemeError> {
        check_name(name).map_err(|reason| ThemeError {
            file: format!("{:?}", name.chars().take(40).collect::<String>()),
            line: None,
            reason,
        })?;
        if let Some(path) = themes_dir.map(|d| d.join(format!("{name}.toml"))) {
            let shown = path.display().to_string();
            match read_regular(&path, TEXT_CAP) {
                Ok(text) => {
                    let mut theme = Self::parse(&shown, &text, None)?;
                    theme.name = name.to_string();
                    return Ok(theme);
                }
                Err(ReadError::NotFound) => {}
                Err(ReadError::Refused(reason)) => {
                    return Err(ThemeError {
                        file: shown,
                        line: None,
                        reason,
                    });
                }
            }
        }
        match BUILTIN.iter().find(|(n, _)| *n == name) {
            Some((n, t)) => Self::parse(n, t, None),
            None => Err(ThemeError {
                file: name.to_string(),
                line: None,
                reason: Self::unknown(themes_dir),
            }),
        }
    }

    /// Why a name is no theme, with the names there are: "no such theme (auto; builtins: …;
    /// user themes: mine, talk in `<themes_dir>`)", or "none in `<themes_dir>`".
    pub(crate) fn unknown(themes_dir: Option<&Path>) -> String {
        let user = Self::available(themes_dir).split_off(BUILTIN.len());
        let user = match (themes_dir, user.is_empty()) {
            (None, _) => "none".to_string(),
            (Some(d), true) => format!("none in {}", d.display()),
            (Some(d), false) => format!("{} in {}", user.join(", "), d.display()),
        };
        format!(
            "no such theme ({AUTO}; builtins: {}; user themes: {user})",
            BUILTIN.map(|(n, _)| n).join(", "),
        )
    }

    /// Names of every theme available: the builtins, then user themes in `themes_dir` (sorted).
    pub(crate) fn available(themes_dir: Option<&Path>) -> Vec<String> {
        let mut names: Vec<String> = BUILTIN.iter().map(|(n, _)| n.to_string()).collect();
        let mut user: Vec<String> = themes_dir
            .and_then(|d| std::fs::read_dir(d).ok())
            .into_iter()
            .flatten()
            .filter_map(|e| {
                let p: PathBuf = e.ok()?.path();
                (p.extension()? == "toml").then(|| p.file_stem()?.to_str().map(str::to_string))?
            })
            .filter(|n| !names.contains(n))
            .collect();
        user.sort();
        names.append(&mut user);
        names
    }

    /// The colour of `role`.
    pub fn color(&self, role: Role) -> Color {
        self.colors[role as usize]
    }

    /// The style of `role`: its colour as foreground on the theme background.
    pub(crate) fn style(&self, role: Role) -> Style {
        Style::new()
            .fg(self.color(role))
            .bg(self.color(Role::Background))
    }

    /// This theme with every colour replaced by the terminal default (for `--color never` and
    /// NO_COLOR): emphasis then comes from modifiers alone.
    pub fn without_color(&self) -> Self {
        Self {
            name: self.name.clone(),
            colors: [Color::Reset; ROLES.len()],
        }
    }
}

/// The emphasis of the focused control, the same in every theme and visible without colour.
pub(crate) const FOCUS_MODIFIER: Modifier = Modifier::BOLD.union(Modifier::REVERSED);

#[cfg(test)]
mod contrast;

#[cfg(test)]
mod tests {
    use super::*;

    /// [`ROLES`] lists every role once, in the order of the enum (so `role as usize` indexes
    /// it), and names round-trip.
    #[test]
    fn roles_are_listed_in_enum_order() {
        for (i, (role, name, _)) in ROLES.iter().enumerate() {
            assert_eq!(*role as usize, i);
            assert_eq!(Role::from_name(name), Some(*role));
            assert_eq!(role.name(), *name);
        }
        assert_eq!(Role::from_name("curv"), None);
    }

    #[test]
    fn every_builtin_parses_and_sets_every_role() {
        for (name, text) in BUILTIN {
            let parsed: ThemeFile = toml::from_str(text).unwrap();
            assert!(parsed.base.is_none(), "{name} must stand alone");
            assert_eq!(
                parsed.colors.len(),
                ROLES.len(),
                "{name} must set every role"
            );
            Theme::parse(name, text, None).unwrap();
        }
    }

    #[test]
    fn default_theme_is_16_colour_safe() {
        let t = Theme::builtin_default();
        for (role, name, _) in ROLES {
            assert!(
                !matches!(t.color(role), Color::Rgb(..) | Color::Indexed(16..)),
                "{name} = {:?}",
                t.color(role)
            );
        }
    }

    #[test]
    fn partial_override_keeps_the_rest() {
        let t = Theme::parse("mine", "[colors]\ncurve = \"#ff8800\"\n", None).unwrap();
        let d = Theme::builtin_default();
        assert_eq!(t.color(Role::Curve), Color::Rgb(0xff, 0x88, 0));
        assert_eq!(t.color(Role::Text), d.color(Role::Text));
        let on_light = Theme::parse("l", "base = \"light\"\n[colors]\nlock = \"red\"\n", None);
        assert_eq!(
            on_light.unwrap().color(Role::Text),
            Theme::load("light", None).unwrap().color(Role::Text)
        );
    }

    #[test]
    fn errors_name_file_and_line() {
        let e = Theme::parse(
            "x.toml",
            "name = \"x\"\n[colors]\ncurve = \"chartreuse\"\n",
            None,
        )
        .unwrap_err();
        assert_eq!((e.file.as_str(), e.line), ("x.toml", Some(3)));
        let e = Theme::parse("y.toml", "[colors]\n\ncurv = \"red\"\n", None).unwrap_err();
        assert_eq!(e.line, Some(3));
        assert!(e.to_string().contains("y.toml:3"), "{e}");
        let e = Theme::parse("z.toml", "[colors\n", None).unwrap_err();
        assert_eq!(e.line, Some(1));
        assert!(Theme::load("nonesuch", None).is_err());
    }

    #[test]
    fn user_themes_go_by_file_stem_and_paths_are_refused() {
        let d = std::env::temp_dir().join(format!("hcs-theme-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        std::fs::write(
            d.join("mine.toml"),
            "name = \"Solarized\"\n[colors]\ncurve = \"red\"\n",
        )
        .unwrap();
        let t = Theme::load("mine", Some(&d)).unwrap();
        assert_eq!(
            (t.name.as_str(), t.color(Role::Curve)),
            ("mine", Color::Red)
        );
        assert!(Theme::available(Some(&d)).contains(&"mine".to_string()));
        std::fs::write(d.parent().unwrap().join("outside.toml"), "[colors]\n").unwrap();
        for bad in ["../outside", "a/b", "a\\b", ".hidden", "", ".."] {
            let e = Theme::load(bad, Some(&d)).unwrap_err();
            assert!(e.reason.starts_with("not a theme name"), "{bad}: {e}");
        }
        let made = std::process::Command::new("mkfifo")
            .arg(d.join("fifo.toml"))
            .status()
            .is_ok_and(|s| s.success());
        if made {
            let e = Theme::load("fifo", Some(&d)).unwrap_err();
            assert!(e.reason.contains("FIFO"), "{e}");
        }
        std::fs::remove_dir_all(&d).unwrap();
    }
}
