//! Query strings with repeated keys (`param=c=20&param=k=10`), which is how
//! a form sends a list, and how the page keeps its state in the URL.

/// The decoded `(key, value)` pairs of a query string, in order.
#[derive(Clone, Debug, Default)]
pub struct Query {
    pairs: Vec<(String, String)>,
}

impl Query {
    /// Decodes `raw` (without the `?`).
    pub fn parse(raw: Option<&str>) -> Query {
        Query {
            pairs: raw
                .map(|r| {
                    form_urlencoded::parse(r.as_bytes())
                        .map(|(k, v)| (k.into_owned(), v.into_owned()))
                        .collect()
                })
                .unwrap_or_default(),
        }
    }

    /// The first value of `key`, when it is present and not blank.
    pub fn get(&self, key: &str) -> Option<&str> {
        self.pairs
            .iter()
            .find(|(k, v)| k == key && !v.trim().is_empty())
            .map(|(_, v)| v.as_str())
    }

    /// Every non-blank value of `key`, in order.
    pub fn all(&self, key: &str) -> Vec<&str> {
        self.pairs
            .iter()
            .filter(|(k, v)| k == key && !v.trim().is_empty())
            .map(|(_, v)| v.as_str())
            .collect()
    }

    /// Whether `key` is present with a value that means yes (`1`, `on`,
    /// `true`: what a checkbox or a link sends).
    pub fn flag(&self, key: &str) -> bool {
        matches!(self.get(key), Some("1" | "on" | "true" | "yes"))
    }

    /// `NAME=VALUE` items of `key` (`param=c=20`) as pairs. Items without a
    /// name are an error that names the key.
    pub fn named(&self, key: &str) -> Result<Vec<(String, String)>, String> {
        self.all(key)
            .into_iter()
            .map(|item| match item.split_once('=') {
                Some((name, value)) if !name.trim().is_empty() => {
                    Ok((name.trim().to_string(), value.to_string()))
                }
                _ => Err(format!(
                    "`{key}={item}` needs the form NAME=VALUE, as in `{key}=c=20`"
                )),
            })
            .collect()
    }

    /// The query re-encoded with only `keys` (in the order given, each
    /// value in order), for links that reproduce a result.
    pub fn encode(&self, keys: &[&str]) -> String {
        let mut out = form_urlencoded::Serializer::new(String::new());
        for key in keys {
            for value in self.all(key) {
                out.append_pair(key, value);
            }
        }
        out.finish()
    }
}
