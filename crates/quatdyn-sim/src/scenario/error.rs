//! Where a scenario's errors stand in its text: the span of a key path, the key path at a byte, and
//! [`ScenarioError::located`] (the error type itself is [`crate::error::ScenarioError`]).

use core::ops::Range;

pub use crate::error::{Position, ScenarioError};

impl ScenarioError {
    /// An error about `path` (a key path, or "" for the file), its span still to be found ([`Self::located`]).
    pub fn at(path: impl Into<String>, reason: impl Into<String>) -> Self {
        ScenarioError { path: path.into(), reason: reason.into(), value: None, span: None }
    }

    /// This error with the span and the written value of its path in `text` (the innermost key of the path
    /// that the text has; nothing when the text has none of it, as for a default).
    #[must_use]
    pub fn located(mut self, text: &str) -> Self {
        if self.span.is_none() {
            if let Some(r) = span_of_path(text, &self.path) {
                self.value = Some(text[r.clone()].trim().to_string()).filter(|v| !v.is_empty() && !v.contains('\n'));
                self.span = Some((position(text, r.start), position(text, r.end)));
            }
        }
        self
    }
}

/// The 1-based line and column of byte offset `at`.
#[must_use]
pub fn position(text: &str, at: usize) -> Position {
    let at = at.min(text.len());
    let before = &text[..at];
    let line = before.matches('\n').count() + 1;
    let column = before.rfind('\n').map_or(before, |i| &before[i + 1..]).chars().count() + 1;
    Position { line, column }
}

/// The byte span of the value of dotted `path` in `text` — the innermost key of the path present, so a missing
/// key points at its table. A path segment "name" also finds the element of an array of tables whose `name` it
/// is (`vehicle.component.warhead.mass`).
#[must_use]
pub fn span_of_path(text: &str, path: &str) -> Option<Range<usize>> {
    use toml::de::{DeTable, DeValue};

    let doc = DeTable::parse(text).ok()?;
    let mut table: &DeTable<'_> = doc.get_ref();
    let mut found: Option<Range<usize>> = None;
    let mut parts = path.split('.').filter(|p| !p.is_empty()).peekable();
    while let Some(part) = parts.next() {
        let Some((_, v)) = table.iter().find(|(k, _)| k.get_ref().as_ref() == part) else { break };
        found = Some(v.span());
        match v.get_ref() {
            DeValue::Table(t) => table = t,
            DeValue::Array(items) => {
                // an array of named tables is addressed by the element's name
                let Some(name) = parts.peek() else { break };
                let hit = items.iter().find_map(|it| match it.get_ref() {
                    DeValue::Table(t) => t
                        .iter()
                        .any(|(k, v)| {
                            k.get_ref().as_ref() == "name"
                                && matches!(v.get_ref(), DeValue::String(s) if s.as_ref() == *name)
                        })
                        .then_some((it.span(), t)),
                    _ => None,
                });
                match hit {
                    Some((span, t)) => {
                        found = Some(span);
                        table = t;
                        parts.next();
                    }
                    None => break,
                }
            }
            _ => break,
        }
    }
    found
}

/// The dotted key path whose key or value holds byte `at` in `text` (the innermost), for errors the TOML reader
/// reports by position alone. A table opened by a `[header]` spans only its header, so the whole tree is searched.
#[must_use]
pub fn path_at(text: &str, at: usize) -> String {
    use toml::de::{DeTable, DeValue};

    fn holds(r: &Range<usize>, at: usize) -> bool {
        r.start <= at && at < r.end
    }

    fn walk(table: &DeTable<'_>, at: usize, path: &mut Vec<String>, best: &mut Vec<String>) {
        for (k, v) in table.iter() {
            path.push(k.get_ref().to_string());
            if (holds(&k.span(), at) || holds(&v.span(), at)) && path.len() > best.len() {
                best.clone_from(path);
            }
            match v.get_ref() {
                DeValue::Table(t) => walk(t, at, path, best),
                DeValue::Array(items) => {
                    for it in items.iter() {
                        let DeValue::Table(t) = it.get_ref() else { continue };
                        let name = t.iter().find(|(k, _)| k.get_ref().as_ref() == "name").and_then(|(_, v)| {
                            match v.get_ref() {
                                DeValue::String(n) => Some(n.to_string()),
                                _ => None,
                            }
                        });
                        let named = name.is_some();
                        if let Some(n) = name {
                            path.push(n);
                        }
                        if holds(&it.span(), at) && path.len() > best.len() {
                            best.clone_from(path);
                        }
                        walk(t, at, path, best);
                        if named {
                            path.pop();
                        }
                    }
                }
                _ => {}
            }
            path.pop();
        }
    }
    let Ok(doc) = DeTable::parse(text) else { return String::new() };
    let mut best = Vec::new();
    walk(doc.get_ref(), at, &mut Vec::new(), &mut best);
    best.join(".")
}
