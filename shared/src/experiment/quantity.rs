//! A number of the setup that may depend on the level: a literal, an expression
//! ([`super::expr`]) or one of the named rules below, which are the laws the original games
//! scaled by (docs/experiments.md "Rules").

use serde::de::Error as _;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

use super::expr::{Bindings, Expr, ExprError};

#[derive(Clone, Debug, PartialEq)]
pub enum Quantity {
    Number(f32),
    Expression { text: String, expr: Expr },
    Rule(Rule),
}

/// The named laws. Each is evaluated in the order the original games computed it, so a
/// built-in game written with them gives the same bits as before.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(tag = "rule", rename_all = "kebab-case", deny_unknown_fields)]
pub enum Rule {
    /// Robot radius `radius_of_one / √n`: the swarm's total area stays that of one robot of
    /// radius `radius_of_one` whatever the count `n`.
    ConstantTotalArea { radius_of_one: f32 },
    /// Force `impulse · r² / 0.25`: proportional to a robot's area, `impulse` at r = 0.5 (the
    /// original's law). With `constant-total-area` the swarm's total force is constant.
    ByArea { impulse: f32 },
    /// Force `impulse · (r / 2) / 0.25`: proportional to a robot's diameter.
    ByDiameter { impulse: f32 },
    /// Noise `force · level / 100`: the level is the noise in percent of the control force.
    PercentOfControl,
}

impl Quantity {
    pub fn expression(text: &str) -> Result<Self, ExprError> {
        Ok(Self::Expression {
            text: text.to_owned(),
            expr: Expr::parse(text)?,
        })
    }

    /// The value, given the names in scope (`level`, `n`, `r`, `force`, …).
    pub fn eval(&self, bindings: Bindings) -> Result<f32, ExprError> {
        let get = |name: &str| {
            bindings
                .iter()
                .find(|(n, _)| *n == name)
                .map(|(_, v)| *v)
                .ok_or_else(|| ExprError(format!("the rule needs {name:?}, which is not known here")))
        };
        match self {
            Self::Number(v) => Ok(*v),
            Self::Expression { expr, .. } => expr.eval(bindings),
            Self::Rule(Rule::ConstantTotalArea { radius_of_one }) => Ok(radius_of_one / libm::sqrtf(get("n")?)),
            Self::Rule(Rule::ByArea { impulse }) => {
                let r = get("r")?;
                Ok(impulse * (r * r / 0.25))
            }
            Self::Rule(Rule::ByDiameter { impulse }) => Ok(impulse * (0.5 * get("r")? / 0.25)),
            Self::Rule(Rule::PercentOfControl) => Ok(get("force")? * get("level")? / 100.0),
        }
    }
}

impl Serialize for Quantity {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Self::Number(v) => s.serialize_f32(*v),
            Self::Expression { text, .. } => s.serialize_str(text),
            Self::Rule(rule) => rule.serialize(s),
        }
    }
}

impl<'de> Deserialize<'de> for Quantity {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        match serde_json::Value::deserialize(d)? {
            serde_json::Value::Number(n) => n
                .as_f64()
                .map(|v| Self::Number(v as f32))
                .ok_or_else(|| D::Error::custom("not a finite number")),
            serde_json::Value::String(text) => {
                Self::expression(&text).map_err(|e| D::Error::custom(format!("bad expression: {e}")))
            }
            v @ serde_json::Value::Object(_) => Rule::deserialize(v).map(Self::Rule).map_err(D::Error::custom),
            other => Err(D::Error::custom(format!(
                "expected a number, an expression in quotes or {{\"rule\": …}}, found {other}"
            ))),
        }
    }
}

#[cfg(feature = "schema")]
impl schemars::JsonSchema for Quantity {
    fn schema_name() -> std::borrow::Cow<'static, str> {
        "Quantity".into()
    }

    fn json_schema(generator: &mut schemars::SchemaGenerator) -> schemars::Schema {
        let rule = generator.subschema_for::<Rule>();
        schemars::json_schema!({
            "description": "A number; an expression in quotes over the names in scope (level, n, r, force; i, col, row in a grid) with + - * / ( ) sqrt floor min max; or a named rule.",
            "anyOf": [{"type": "number"}, {"type": "string"}, rule]
        })
    }
}
