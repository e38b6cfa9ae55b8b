//! The GPU reflection methods `compare` can judge. Each is a way of producing the water
//! pass's reflection layer; add a variant (and its settings mapping) to compare another.

use water_ssr::SsrSettings;

use crate::UsageError;

/// A GPU reflection method.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// The seed's view-space linear march with depth bias and binary-search refinement.
    Linear,
}

impl Method {
    /// Every method, in report order.
    pub const ALL: [Method; 1] = [Method::Linear];

    /// Name on the command line and in results.
    pub fn name(self) -> &'static str {
        match self {
            Method::Linear => "linear",
        }
    }

    /// One line for the report.
    pub fn description(self) -> &'static str {
        match self {
            Method::Linear => "the seed's view-space linear march, depth bias hit test, binary-search refinement",
        }
    }

    /// The SSR settings that run this method, starting from the user's (flag-adjusted) ones.
    pub fn settings(self, user: &SsrSettings) -> SsrSettings {
        match self {
            Method::Linear => user.clone(),
        }
    }

    /// `all`, or method names separated by commas.
    pub fn parse_list(spec: &str) -> Result<Vec<Method>, UsageError> {
        if spec.trim() == "all" {
            return Ok(Self::ALL.to_vec());
        }
        spec.split(',')
            .map(str::trim)
            .map(|name| {
                Self::ALL.into_iter().find(|m| m.name() == name).ok_or_else(|| {
                    let known: Vec<&str> = Self::ALL.iter().map(|m| m.name()).collect();
                    UsageError(format!("--method: unknown method `{name}`; known: all, {}", known.join(", ")))
                })
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn method_lists() {
        assert_eq!(Method::parse_list("all").unwrap(), Method::ALL.to_vec());
        assert_eq!(Method::parse_list("linear").unwrap(), vec![Method::Linear]);
        let err = Method::parse_list("linear,hiz").unwrap_err().to_string();
        assert!(err.contains("`hiz`") && err.contains("linear"), "{err}");
    }
}
