//! The report's prose as templates (`*.md.j2` beside this file), rendered by minijinja
//! with a `fixed(n)` filter that writes a number as Rust's `{:.n}` does, so the numbers
//! read as they did when the prose was written with `format!`.

use anyhow::{Context, Result};
use minijinja::{AutoEscape, Environment};

/// The templates, by name.
const TEMPLATES: [(&str, &str); 1] = [("opening.md.j2", include_str!("opening.md.j2"))];

/// Renders the template `name` with the values of `context` (a JSON object).
pub(crate) fn render(name: &str, context: &serde_json::Value) -> Result<String> {
    let mut env = Environment::new();
    env.set_auto_escape_callback(|_| AutoEscape::None);
    env.set_trim_blocks(true);
    env.set_lstrip_blocks(true);
    env.set_keep_trailing_newline(true);
    env.set_undefined_behavior(minijinja::UndefinedBehavior::Strict);
    env.add_filter("fixed", |x: f64, digits: usize| format!("{x:.digits$}"));
    for (n, text) in TEMPLATES {
        env.add_template(n, text).with_context(|| format!("the report's template {n}"))?;
    }
    env.get_template(name)
        .and_then(|t| t.render(minijinja::Value::from_serialize(context)))
        .with_context(|| format!("rendering the report's template {name}"))
}
