//! The report's prose as templates (`*.md.j2` beside this file), rendered by minijinja
//! with the filters `fixed(n)`, `signed(n)` and `sci(n)`, which write a number as Rust's
//! `{:.n}`, `{:+.n}` and `{:.ne}` do, so the numbers read as they did when the prose was
//! written with `format!`.

use anyhow::{Context, Result};
use minijinja::{AutoEscape, Environment};

/// The templates, by name.
const TEMPLATES: [(&str, &str); 11] = [
    ("opening.md.j2", include_str!("opening.md.j2")),
    ("station_keeping.md.j2", include_str!("station_keeping.md.j2")),
    ("diagnosis.md.j2", include_str!("diagnosis.md.j2")),
    ("diagnosis_text.md.j2", include_str!("diagnosis_text.md.j2")),
    ("es.md.j2", include_str!("es.md.j2")),
    ("passive.md.j2", include_str!("passive.md.j2")),
    ("absorber_es.md.j2", include_str!("absorber_es.md.j2")),
    ("absorber_text.md.j2", include_str!("absorber_text.md.j2")),
    ("fins.md.j2", include_str!("fins.md.j2")),
    ("hydro.md.j2", include_str!("hydro.md.j2")),
    ("replays.md.j2", include_str!("replays.md.j2")),
];

/// The templates with the filters, ready to render.
fn environment() -> Result<Environment<'static>> {
    let mut env = Environment::new();
    env.set_auto_escape_callback(|_| AutoEscape::None);
    env.set_trim_blocks(true);
    env.set_lstrip_blocks(true);
    env.set_keep_trailing_newline(true);
    env.set_undefined_behavior(minijinja::UndefinedBehavior::Strict);
    env.add_filter("fixed", |x: f64, digits: usize| format!("{x:.digits$}"));
    env.add_filter("signed", |x: f64, digits: usize| format!("{x:+.digits$}"));
    env.add_filter("sci", |x: f64, digits: usize| format!("{x:.digits$e}"));
    for (n, text) in TEMPLATES {
        env.add_template(n, text).with_context(|| format!("the report's template {n}"))?;
    }
    Ok(env)
}

/// Renders the template `name` with the values of `context` (a JSON object).
pub(crate) fn render(name: &str, context: &serde_json::Value) -> Result<String> {
    environment()?
        .get_template(name)
        .and_then(|t| t.render(minijinja::Value::from_serialize(context)))
        .with_context(|| format!("rendering the report's template {name}"))
}

#[cfg(test)]
mod tests {
    #[test]
    fn every_template_parses_and_numbers_read_as_format_writes_them() {
        let env = super::environment().unwrap();
        let (x, y) = (-2.345678f64, 12_345_678.9f64);
        let v = serde_json::json!({"x": x, "y": y});
        let got = env
            .render_str("{{ x|fixed(2) }} {{ x|signed(1) }} {{ y|sci(3) }} {{ y|fixed(0) }}", v)
            .unwrap();
        assert_eq!(got, format!("{x:.2} {x:+.1} {y:.3e} {y:.0}"));
    }
}
