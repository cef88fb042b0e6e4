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
