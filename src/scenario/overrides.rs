//! `--set KEY=VALUE`: override any scenario key by its dotted path.

/// One override: a dotted key path and a TOML value.
#[derive(Debug, Clone, PartialEq)]
pub struct Override {
    /// Dotted path, e.g. `current.north` or `vehicles.follower.follow.range_m`.
    pub key: String,
    /// The value. Parsed as a TOML value (`0.2`, `true`, `[1, 2]`, `"rk4"`); a bare
    /// word that is not TOML is taken as a string (`rk4`).
    pub value: toml::Value,
}

impl Override {
    /// Parses `KEY=VALUE`.
    pub fn parse(s: &str) -> Result<Override, String> {
        let (key, raw) = s
            .split_once('=')
            .ok_or_else(|| format!("--set '{s}': expected KEY=VALUE, e.g. current.north=0.2"))?;
        let key = key.trim();
        if key.is_empty() || key.split('.').any(|p| p.trim().is_empty()) {
            return Err(format!("--set '{s}': the key '{key}' has an empty part"));
        }
        let raw = raw.trim();
        if raw.is_empty() {
            return Err(format!("--set '{s}': no value after '='"));
        }
        let value = match toml::from_str::<toml::Table>(&format!("v = {raw}")) {
            Ok(mut t) => t.remove("v").expect("parsed the key v"),
            Err(_)
                if raw
                    .chars()
                    .all(|c| c.is_alphanumeric() || "-_./".contains(c)) =>
            {
                toml::Value::String(raw.to_string())
            }
            Err(e) => {
                return Err(format!(
                    "--set '{s}': '{raw}' is not a TOML value ({})",
                    e.message()
                ));
            }
        };
        Ok(Override {
            key: key.to_string(),
            value,
        })
    }

    /// Writes the value into the document, creating tables on the way.
    pub fn apply(&self, root: &mut toml::Table) -> Result<(), String> {
        let parts: Vec<&str> = self.key.split('.').map(str::trim).collect();
        let (last, parents) = parts.split_last().expect("non-empty key");
        let mut table = root;
        let mut walked = String::new();
        for p in parents {
            if !walked.is_empty() {
                walked.push('.');
            }
            walked.push_str(p);
            let entry = table
                .entry(p.to_string())
                .or_insert_with(|| toml::Value::Table(toml::Table::new()));
            table = match entry {
                toml::Value::Table(t) => t,
                other => return Err(format!("'{walked}' is a {}, not a table", other.type_str())),
            };
        }
        table.insert(last.to_string(), self.value.clone());
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_numbers_words_and_arrays() {
        assert_eq!(
            Override::parse("current.north=0.2").unwrap().value,
            toml::Value::Float(0.2)
        );
        assert_eq!(
            Override::parse("a.b=rk4").unwrap().value,
            toml::Value::String("rk4".into())
        );
        assert!(matches!(
            Override::parse("a=[1, 2]").unwrap().value,
            toml::Value::Array(_)
        ));
        assert!(Override::parse("novalue").is_err());
        assert!(Override::parse("a..b=1").is_err());
        assert!(Override::parse("a=").is_err());
    }

    #[test]
    fn applies_into_nested_tables() {
        let mut t: toml::Table = toml::from_str("[current]\nnorth = 0.0\nx = 1").unwrap();
        Override::parse("current.east=-0.1")
            .unwrap()
            .apply(&mut t)
            .unwrap();
        Override::parse("new.deep.key=3")
            .unwrap()
            .apply(&mut t)
            .unwrap();
        assert_eq!(t["current"]["east"].as_float(), Some(-0.1));
        assert_eq!(t["new"]["deep"]["key"].as_integer(), Some(3));
        assert!(
            Override::parse("current.north.deep=1")
                .unwrap()
                .apply(&mut t)
                .is_err()
        );
    }
}
