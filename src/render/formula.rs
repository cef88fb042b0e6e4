//! Displayed mathematics ([`Formula`]) in the three print styles of
//! [`crate::symbolic::print`]: ASCII, Unicode and LaTeX. (MathML, which is
//! markup rather than a string of tokens, has its own file.)
//!
//! This is also the one printer of a complex root: `−1/2 ± (√7/2)i`,
//! `±√2·i`, `2i`.

use crate::symbolic::formula::{Formula, Rel};
use crate::symbolic::print::{print, Style};
use crate::symbolic::Expr;

/// A formula in `style`.
pub fn formula(f: &Formula, style: Style) -> String {
    let mut out = String::new();
    write(f, style, &mut out);
    out
}

/// A relation in `style`.
pub fn relation(rel: Rel, style: Style) -> &'static str {
    match (rel, style) {
        (Rel::Eq, _) => "=",
        (Rel::Approx, Style::Latex) => "\\approx",
        (Rel::Approx, Style::Ascii) => "~=",
        (Rel::Approx, Style::Unicode) => "≈",
        (Rel::Lt, _) => "<",
        (Rel::Gt, _) => ">",
        (Rel::Le, Style::Latex) => "\\le",
        (Rel::Le, Style::Ascii) => "<=",
        (Rel::Le, Style::Unicode) => "≤",
        (Rel::Ge, Style::Latex) => "\\ge",
        (Rel::Ge, Style::Ascii) => ">=",
        (Rel::Ge, Style::Unicode) => "≥",
        (Rel::Ne, Style::Latex) => "\\ne",
        (Rel::Ne, Style::Ascii) => "!=",
        (Rel::Ne, Style::Unicode) => "≠",
        (Rel::Implies, Style::Latex) => "\\;\\Rightarrow\\;",
        (Rel::Implies, Style::Ascii) => "=>",
        (Rel::Implies, Style::Unicode) => "⇒",
    }
}

fn write(f: &Formula, style: Style, out: &mut String) {
    match f {
        Formula::Expr(e) => out.push_str(&print(e, style)),
        Formula::Chain(first, rest) => {
            write(first, style, out);
            for (rel, next) in rest {
                out.push(' ');
                out.push_str(relation(*rel, style));
                out.push(' ');
                write(next, style, out);
            }
        }
        Formula::PlusMinus(a, b) => {
            let pm = match style {
                Style::Latex => "\\pm",
                Style::Ascii => "+-",
                Style::Unicode => "±",
            };
            match a {
                Some(a) => {
                    write(a, style, out);
                    out.push(' ');
                    out.push_str(pm);
                    out.push(' ');
                }
                None => {
                    out.push_str(pm);
                    if style == Style::Latex {
                        out.push(' ');
                    }
                }
            }
            write(b, style, out);
        }
        Formula::Complex { re, im, plus_minus } => {
            out.push_str(&complex(re, im, *plus_minus, style));
        }
        Formula::Seq(items) => {
            let separator = if style == Style::Latex { " \\; " } else { " " };
            for (i, item) in items.iter().enumerate() {
                if i > 0 {
                    out.push_str(separator);
                }
                write(item, style, out);
            }
        }
        Formula::Sum(items) => {
            for (i, item) in items.iter().enumerate() {
                if i > 0 {
                    out.push_str(" + ");
                }
                write(item, style, out);
            }
        }
        Formula::List(items) => {
            let separator = if style == Style::Latex { ",\\; " } else { ", " };
            for (i, item) in items.iter().enumerate() {
                if i > 0 {
                    out.push_str(separator);
                }
                write(item, style, out);
            }
        }
        Formula::System(lines) => {
            if style == Style::Latex {
                out.push_str("\\begin{cases} ");
                for (i, line) in lines.iter().enumerate() {
                    if i > 0 {
                        out.push_str(" \\\\ ");
                    }
                    write(line, style, out);
                }
                out.push_str(" \\end{cases}");
            } else {
                for (i, line) in lines.iter().enumerate() {
                    if i > 0 {
                        out.push_str(" and ");
                    }
                    write(line, style, out);
                }
            }
        }
        Formula::Apply { name, primes, arg } => {
            out.push_str(&print(&Expr::Deriv(name.clone(), *primes), style));
            out.push_str(if style == Style::Latex {
                "\\left("
            } else {
                "("
            });
            write(arg, style, out);
            out.push_str(if style == Style::Latex {
                "\\right)"
            } else {
                ")"
            });
        }
        Formula::Words(w) => {
            if style == Style::Latex {
                out.push_str("\\text{");
                out.push_str(&escape_text(w));
                out.push('}');
            } else {
                out.push_str(w);
            }
        }
    }
}

/// `re ± im·i` (or `re − |im|i`), as a root is written: no `0 +` for a
/// purely imaginary root, `i` for a unit imaginary part, brackets only where
/// the magnitude has an operator that i would otherwise bind to.
pub fn complex(re: &Expr, im: &Expr, plus_minus: bool, style: Style) -> String {
    let show = |e: &Expr| print(e, style);
    let minus = if style == Style::Unicode { "−" } else { "-" };
    if im.is_zero() {
        return show(re);
    }
    let negative = crate::symbolic::print::is_negative_term(im);
    let magnitude = if negative {
        Expr::neg(im.clone())
    } else {
        im.clone()
    };
    let imaginary = match &magnitude {
        Expr::Num(n) if n.is_one() => "i".to_string(),
        // Unicode `2/3i` could be read as 2/(3i): a fraction is bracketed.
        Expr::Num(n) if style == Style::Unicode && !n.is_integer() && !n.is_decimal() => {
            format!("({})i", show(&magnitude))
        }
        Expr::Num(_) => match style {
            Style::Ascii => format!("{}*i", show(&magnitude)),
            Style::Latex => format!("{}\\,i", show(&magnitude)),
            Style::Unicode => format!("{}i", show(&magnitude)),
        },
        Expr::Sym(_) | Expr::Pow(..) | Expr::Call(..) => match style {
            // Unicode `√2i` could be read as √(2i): write `√2·i`.
            Style::Ascii => format!("{}*i", show(&magnitude)),
            Style::Latex => format!("{}\\,i", show(&magnitude)),
            Style::Unicode => format!("{}·i", show(&magnitude)),
        },
        other => match style {
            Style::Ascii => format!("({})*i", show(other)),
            Style::Latex => format!("\\left({}\\right) i", show(other)),
            Style::Unicode => format!("({})i", show(other)),
        },
    };
    let sign = if plus_minus {
        match style {
            Style::Latex => "\\pm",
            Style::Ascii => "+-",
            Style::Unicode => "±",
        }
    } else if negative {
        minus
    } else {
        "+"
    };
    if re.is_zero() {
        return match (plus_minus, negative) {
            (true, _) if style == Style::Latex => format!("{sign} {imaginary}"),
            (true, _) => format!("{sign}{imaginary}"),
            (false, true) => format!("{minus}{imaginary}"),
            (false, false) => imaginary,
        };
    }
    format!("{} {sign} {imaginary}", show(re))
}

/// Escapes words for LaTeX's `\text{}` and for text mode, with the Unicode the
/// words may hold (`c² > 4·k·m`, `Amplitude–phase`, `± 2`, `José`) written as
/// LaTeX, so output is plain ASCII and compiles with any TeX engine and input
/// encoding. `<`, `>` and `|` are `\textless{}`, `\textgreater{}` and
/// `\textbar{}`: as themselves they print `¡`, `¿` and `—` in the default OT1
/// font encoding. Latin letters with diacritics are accent commands (`\'{e}`;
/// a few, `\dh{}`, need `\usepackage[T1]{fontenc}`, which the documents this
/// program writes load); any other character without a LaTeX spelling is shown
/// as its code point, `[U+4E2D]`, rather than as a wrong glyph. The ligatures
/// TeX makes of `''`, `--` and `,,` (`x''` would print as `x”`) are broken.
pub fn escape_text(t: &str) -> String {
    let mut out = String::new();
    let mut chars = t.chars().peekable();
    while let Some(ch) = chars.next() {
        // A letter with a combining dot or diaeresis above (`θ̇`, `ẍ` typed
        // as x + U+0308): Newton's notation for a derivative.
        if let Some(accent) = chars.peek().and_then(|&next| match next {
            '\u{307}' => Some("\\dot"),
            '\u{308}' => Some("\\ddot"),
            _ => None,
        }) {
            let letter = if ch.is_ascii_alphabetic() {
                Some(ch.to_string())
            } else {
                crate::symbolic::print::latex_letter(ch).map(str::to_string)
            };
            if let Some(letter) = letter {
                chars.next();
                out.push_str(&format!("${accent}{{{letter}}}$"));
                continue;
            }
        }
        match ch {
            '\'' | '-' | ',' if chars.peek() == Some(&ch) => {
                out.push(ch);
                out.push_str("{}");
            }
            '\\' => out.push_str("\\textbackslash{}"),
            '&' | '%' | '#' | '_' | '$' | '{' | '}' => {
                out.push('\\');
                out.push(ch);
            }
            '^' => out.push_str("\\^{}"),
            '~' => out.push_str("\\~{}"),
            '<' => out.push_str("\\textless{}"),
            '>' => out.push_str("\\textgreater{}"),
            '|' => out.push_str("\\textbar{}"),
            '²' => out.push_str("$^2$"),
            '³' => out.push_str("$^3$"),
            '¹' => out.push_str("$^1$"),
            '·' => out.push_str("$\\cdot$"),
            '±' => out.push_str("$\\pm$"),
            '∓' => out.push_str("$\\mp$"),
            '°' => out.push_str("$^\\circ$"),
            'µ' => out.push_str("$\\mu$"),
            '∞' => out.push_str("$\\infty$"),
            '→' => out.push_str("$\\to$"),
            '−' => out.push_str("$-$"),
            '–' => out.push_str("--"),
            '—' => out.push_str("---"),
            '…' => out.push_str("\\ldots{}"),
            '‘' => out.push('`'),
            '’' => out.push('\''),
            '“' => out.push_str("``"),
            '”' => out.push_str("''"),
            '\u{a0}' => out.push('~'),
            '≤' => out.push_str("$\\le$"),
            '≥' => out.push_str("$\\ge$"),
            '≠' => out.push_str("$\\ne$"),
            '≈' => out.push_str("$\\approx$"),
            '√' => out.push_str("$\\surd$"),
            'ẋ' => out.push_str("$\\dot{x}$"),
            'ẍ' => out.push_str("$\\ddot{x}$"),
            '½' => out.push_str("$\\frac{1}{2}$"),
            '¼' => out.push_str("$\\frac{1}{4}$"),
            '¾' => out.push_str("$\\frac{3}{4}$"),
            '′' => out.push('\''),
            '″' => out.push_str("''"),
            c if c.is_ascii() => out.push(c),
            c => match crate::symbolic::print::latex_letter(c) {
                Some(command) => {
                    out.push('$');
                    out.push_str(command);
                    out.push('$');
                }
                None => match super::latin::latin_letter(c) {
                    Some(letter) => out.push_str(letter),
                    None => out.push_str(&format!("{{[}}U+{:04X}{{]}}", u32::from(c))),
                },
            },
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::{complex, escape_text, Style};
    use crate::symbolic::{Expr, Number};

    #[test]
    fn an_imaginary_fraction_is_bracketed_in_unicode() {
        let frac = |n, d| Expr::Num(Number::fraction(n, d).unwrap());
        // `2/3i` would read as 2/(3i).
        assert_eq!(
            complex(&Expr::int(0), &frac(-2, 3), false, Style::Unicode),
            "−(2/3)i"
        );
        assert_eq!(
            complex(&frac(-1, 2), &frac(1, 2), true, Style::Unicode),
            "−1/2 ± (1/2)i"
        );
        assert_eq!(
            complex(&Expr::int(0), &Expr::int(3), false, Style::Unicode),
            "3i"
        );
        assert_eq!(
            complex(&Expr::int(0), &frac(2, 3), false, Style::Ascii),
            "2/3*i"
        );
    }

    #[test]
    fn text_prints_right_with_pdflatex_and_stays_ascii() {
        for (text, latex) in [
            ("c^2 < 4mk", "c\\^{}2 \\textless{} 4mk"),
            ("a > b | c", "a \\textgreater{} b \\textbar{} c"),
            ("± 2 mm", "$\\pm$ 2 mm"),
            ("N·s/m", "N$\\cdot$s/m"),
            (
                "José, Ærø, łódź",
                "Jos\\'{e}, \\AE{}r\\o{}, \\l{}\\'{o}d\\'{z}",
            ),
            ("x'' - x", "x'{}' - x"),
            ("中", "{[}U+4E2D{]}"),
            ("ẍ + ẋ", "$\\ddot{x}$ + $\\dot{x}$"),
            ("θ\u{307} and x\u{308}", "$\\dot{\\theta}$ and $\\ddot{x}$"),
            ("½ m v", "$\\frac{1}{2}$ m v"),
        ] {
            let out = escape_text(text);
            assert_eq!(out, latex, "{text}");
            assert!(out.is_ascii());
        }
    }
}
