//! Rendering a [`Solution`] of `solve`.

use crate::ode::steps::{characteristic, significant};
use crate::ode::Solution;
use crate::symbolic::eval::eval_real;
use crate::symbolic::print::{ascii, latex, print, unicode, Style};
use crate::symbolic::Expr;
use serde_json::{json, Value};

fn equation_ascii(s: &Solution) -> String {
    format!("{} = {}", ascii(&s.equation.lhs), ascii(&s.equation.rhs))
}

fn constant_value(e: &Expr) -> Value {
    if e.is_constant() {
        match eval_real(e, &Default::default()) {
            Ok(v) if v.is_finite() => json!(v),
            _ => Value::Null,
        }
    } else {
        Value::Null
    }
}

fn root_exact(re: &Expr, im: &Expr) -> String {
    root_in(re, im, Style::Ascii)
}

fn root_in(re: &Expr, im: &Expr, style: Style) -> String {
    let show = |e: &Expr| print(e, style);
    let star = if style == Style::Ascii { "*" } else { "" };
    let minus = if style == Style::Ascii { "-" } else { "−" };
    if im.is_zero() {
        return show(re);
    }
    let negative = matches!(im, Expr::Num(n) if n.is_negative())
        || matches!(im, Expr::Mul(xs) if matches!(xs.first(), Some(Expr::Num(n)) if n.is_negative()));
    let magnitude = if negative {
        Expr::neg(im.clone())
    } else {
        im.clone()
    };
    let imaginary = match &magnitude {
        Expr::Num(n) if n.is_one() => "i".to_string(),
        Expr::Num(_) | Expr::Sym(_) | Expr::Pow(..) | Expr::Call(..) => {
            // Unicode `√2i` could be read as √(2i): write `√2·i` (a plain
            // number stays `2i`).
            let dot = if style == Style::Unicode && !matches!(magnitude, Expr::Num(_)) {
                "·"
            } else {
                star
            };
            format!("{}{dot}i", show(&magnitude))
        }
        other => format!("({}){star}i", show(other)),
    };
    if re.is_zero() {
        return if negative {
            format!("{minus}{imaginary}")
        } else {
            imaginary
        };
    }
    format!(
        "{} {} {imaginary}",
        show(re),
        if negative { minus } else { "+" }
    )
}

/// The JSON form documented in the README.
pub fn json(s: &Solution) -> Value {
    let roots: Value = match &s.roots {
        Some(roots) => roots
            .iter()
            .map(|r| {
                json!({
                    "re": r.value.map(|z| z.re),
                    "im": r.value.map(|z| z.im),
                    "exact": root_exact(&r.re, &r.im),
                })
            })
            .collect(),
        None => Value::Null,
    };
    let cases: Vec<Value> = s
        .cases
        .iter()
        .map(|c| {
            json!({
                "condition": c.condition[0],
                "regime": c.regime.code(),
                "solution": c.particular.as_ref().map(ascii),
                "general_solution": ascii(&c.general),
            })
        })
        .collect();
    let steps: Vec<Value> = s
        .steps()
        .iter()
        .map(|st| json!({"title": st.title, "text": st.text, "latex": st.latex}))
        .collect();
    let mut out = json!({
        "equation": equation_ascii(s),
        "dependent": s.form.dependent,
        "m": ascii(&s.form.m),
        "c": ascii(&s.form.c),
        "k": ascii(&s.form.k),
        "b": ascii(&s.b),
        "a2": ascii(&s.a2),
        "b_value": constant_value(&s.b),
        "a2_value": constant_value(&s.a2),
        "characteristic": format!("{} = 0", ascii(&characteristic(s))),
        "roots": roots,
        "regime": s.regime.map(|r| r.code()).unwrap_or("depends"),
        "oscillator": s.oscillator,
        "solution": s.particular.as_ref().map(ascii),
        "general_solution": ascii(&s.general),
        "amplitude_phase": s.amplitude_phase.as_ref().map(ascii),
        "notes": s.notes,
        "steps": steps,
    });
    if !cases.is_empty() {
        out["cases"] = Value::Array(cases);
    }
    out
}

/// For a person in a terminal.
pub fn text(s: &Solution) -> String {
    let x = &s.form.dependent;
    let mut out = String::new();
    out.push_str(&format!(
        "Equation:  {} = {}\n",
        unicode(&s.equation.lhs),
        unicode(&s.equation.rhs)
    ));
    out.push_str(&format!(
        "Regime:    {}\n",
        s.regime
            .map(|r| r.words())
            .unwrap_or("depends on the coefficients")
    ));
    if let Some(roots) = &s.roots {
        for (i, r) in roots.iter().enumerate() {
            // Unicode minus signs throughout, and no `0 + 2i` for a purely
            // imaginary root.
            let real = |v: f64| significant(v).replacen('-', "−", 1);
            let approx = r
                .value
                .map(|z| {
                    if z.im == 0.0 {
                        format!(" ≈ {}", real(z.re))
                    } else if z.re == 0.0 {
                        format!(" ≈ {}i", real(z.im))
                    } else {
                        format!(
                            " ≈ {} {} {}i",
                            real(z.re),
                            if z.im < 0.0 { "−" } else { "+" },
                            significant(z.im.abs())
                        )
                    }
                })
                .unwrap_or_default();
            out.push_str(&format!(
                "Root s{}:   {}{approx}\n",
                i + 1,
                root_in(&r.re, &r.im, Style::Unicode)
            ));
        }
    }
    match &s.particular {
        Some(p) => out.push_str(&format!("Solution:  {x}(t) = {}\n", unicode(p))),
        None => out.push_str(&format!("General:   {x}(t) = {}\n", unicode(&s.general))),
    }
    if let Some(ap) = &s.amplitude_phase {
        out.push_str(&format!("           {x}(t) = {}\n", unicode(ap)));
    }
    for case in &s.cases {
        let shown = case.particular.as_ref().unwrap_or(&case.general);
        out.push_str(&format!(
            "  if {}: {}, {x}(t) = {}\n",
            case.condition[1],
            case.regime.words(),
            unicode(shown)
        ));
    }
    for note in &s.notes {
        out.push_str(&format!("Note:      {note}\n"));
    }
    out.push_str("\nSteps:\n");
    for (i, st) in s.steps().iter().enumerate() {
        out.push_str(&format!("{:>2}. {}\n    {}\n", i + 1, st.title, st.text));
    }
    out
}

/// An `align*` fragment; with `standalone`, a whole compilable document.
pub fn latex_doc(s: &Solution, standalone: bool) -> String {
    let mut body = String::from("\\begin{align*}\n");
    let steps = s.steps();
    let n = steps.len();
    for (i, st) in steps.iter().enumerate() {
        let end = if i + 1 < n { " \\\\" } else { "" };
        body.push_str(&format!(
            "&\\text{{{}:}} && {}{end}\n",
            escape_text(&st.title),
            st.latex
        ));
    }
    body.push_str("\\end{align*}\n");
    if !standalone {
        return body;
    }
    format!(
        "\\documentclass{{article}}\n\\usepackage{{amsmath}}\n\\usepackage[margin=2cm]{{geometry}}\n\\begin{{document}}\n\\section*{{Solving ${}$}}\n{body}\\end{{document}}\n",
        latex_equation(s)
    )
}

fn latex_equation(s: &Solution) -> String {
    format!("{} = {}", latex(&s.equation.lhs), latex(&s.equation.rhs))
}

/// Escapes a title for `\\text{}`; the Unicode of the titles (`Case c² > 4·k·m`,
/// `Amplitude–phase form`) becomes LaTeX, so the document is plain ASCII and
/// compiles with any TeX engine and input encoding.
fn escape_text(t: &str) -> String {
    let mut out = String::new();
    for ch in t.chars() {
        match ch {
            '\\' => out.push_str("\\textbackslash{}"),
            '&' | '%' | '#' | '_' | '$' | '{' | '}' => {
                out.push('\\');
                out.push(ch);
            }
            '²' => out.push_str("$^2$"),
            '³' => out.push_str("$^3$"),
            '·' => out.push_str("$\\cdot$"),
            '−' => out.push_str("$-$"),
            '–' => out.push_str("--"),
            '≤' => out.push_str("$\\le$"),
            '≥' => out.push_str("$\\ge$"),
            '≠' => out.push_str("$\\ne$"),
            '√' => out.push_str("$\\surd$"),
            'θ' => out.push_str("$\\theta$"),
            'ω' => out.push_str("$\\omega$"),
            c if c.is_ascii() => out.push(c),
            c => out.push_str(&format!("\\symbol{{{}}}", c as u32)),
        }
    }
    out
}

/// Markdown with `$…$` math, which GitHub renders.
pub fn markdown(s: &Solution) -> String {
    let mut out = format!("## Solving ${}$\n\n", latex_equation(s));
    out.push_str(&format!(
        "**Regime:** {}\n\n",
        s.regime
            .map(|r| r.words())
            .unwrap_or("depends on the coefficients")
    ));
    for (i, st) in s.steps().iter().enumerate() {
        out.push_str(&format!(
            "{}. **{}.** ${}$\n\n   {}\n\n",
            i + 1,
            st.title,
            st.latex,
            st.text
        ));
    }
    out
}
