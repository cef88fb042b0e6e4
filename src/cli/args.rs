//! Arguments shared by the commands that take a system: initial values and
//! parameter values.

/// `--x0`, `--v0` and `--param`, flattened into `solve`, `check` and
/// `identities`.
#[derive(clap::Args, Debug, Clone)]
pub struct SystemArgs {
    /// x(0): a number or an expression (`-1/2`, `pi/4`, `x0`).
    #[arg(long, allow_hyphen_values = true, value_name = "EXPR")]
    pub x0: Option<String>,
    /// x'(0): a number or an expression (`-2`, `v0`).
    #[arg(long, allow_hyphen_values = true, value_name = "EXPR")]
    pub v0: Option<String>,
    /// A value for a symbol of the equation: NAME=EXPR (repeatable).
    #[arg(long = "param", value_name = "NAME=EXPR", allow_hyphen_values = true)]
    pub params: Vec<String>,
}

/// Splits `NAME=VALUE` items. A name given twice is an error: which value
/// was meant cannot be guessed.
pub fn parse_params(items: &[String]) -> Result<Vec<(String, String)>, String> {
    let mut out: Vec<(String, String)> = Vec::with_capacity(items.len());
    for item in items {
        let (name, value) = match item.split_once('=') {
            Some((name, value)) if !name.trim().is_empty() => (name.trim(), value),
            _ => {
                return Err(format!(
                    "`--param {item}` needs the form NAME=EXPR, as in `--param c=20`"
                ))
            }
        };
        if let Some((_, first)) = out.iter().find(|(n, _)| n == name) {
            return Err(format!(
                "--param {name} is given twice (`{name}={first}` and `{name}={value}`); give each symbol one value"
            ));
        }
        out.push((name.to_string(), value.to_string()));
    }
    Ok(out)
}

/// Refuses a parameter value whose name is no symbol of the equation, its
/// initial values or the command's `others` (the answer of `check`, the
/// `--until` and `--step` of `simulate`): `--param K=10` for `m x'' + k x
/// = 0` would otherwise be ignored, and `k` drawn at random (`check`) or
/// left a letter (`solve`). What cannot be read is left for the solver to
/// report.
pub fn refuse_unknown_params(
    params: &[(String, String)],
    equation: &str,
    x0: Option<&str>,
    v0: Option<&str>,
    others: &[&str],
) -> Result<(), String> {
    if params.is_empty() {
        return Ok(());
    }
    let Ok((equation, [x0, v0])) = oscillate::ode::initial_value_problem(equation, x0, v0) else {
        return Ok(());
    };
    let texts = [x0, v0].into_iter().flatten().map(|v| v.text);
    let Some(mut symbols) =
        oscillate::syntax::symbols_read(Some(equation), texts.chain(others.iter().copied()))
    else {
        return Ok(());
    };
    symbols.remove("t");
    let known: Vec<&str> = symbols.iter().map(String::as_str).collect();
    for (name, _) in params {
        if symbols.contains(name) {
            continue;
        }
        let hint = oscillate::suggest::did_you_mean(name, &known)
            .map(|s| format!(" (did you mean `{s}`? names are case-sensitive)"))
            .unwrap_or_default();
        let listed = if known.is_empty() {
            "it has no symbols to give values to".to_string()
        } else {
            format!("the symbols there are {}", known.join(", "))
        };
        return Err(format!(
            "a value is given for `{name}`, which is no symbol of the equation, its initial values or anything else the command reads{hint}; {listed}"
        ));
    }
    Ok(())
}
