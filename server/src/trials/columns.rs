//! How typed values are kept in the stores' columns: a value as its JSON text ([`JsonText`])
//! and a seed as a signed 64-bit integer. Below every table's module (the rows, the
//! assignments, the held levels), so each reads and writes the same way.

use serde::de::DeserializeOwned;
use serde::Serialize;
use sqlx::any::{Any, AnyTypeInfo};
use sqlx::encode::IsNull;
use sqlx::error::BoxDynError;
use sqlx::{Decode, Encode, Type};

/// A value stored as JSON text (`trials.parameter` and `trials.input_log`, the assignments'
/// and the imported rows' parameters: a bare number or a bare string). Bound and decoded
/// as such, so a column reads back as the type it was written from.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct JsonText<T>(pub T);

impl<T: DeserializeOwned> JsonText<T> {
    /// The value of a column's text (the readers that leave out a value that does not
    /// parse, as the results do, read the text and call this).
    pub fn parse(text: &str) -> Result<T, serde_json::Error> {
        serde_json::from_str(text)
    }
}

impl<T> Type<Any> for JsonText<T> {
    fn type_info() -> AnyTypeInfo {
        <String as Type<Any>>::type_info()
    }
}

impl<T: Serialize> Encode<'_, Any> for JsonText<T> {
    fn encode_by_ref(&self, buf: &mut <Any as sqlx::Database>::ArgumentBuffer) -> Result<IsNull, BoxDynError> {
        <String as Encode<'_, Any>>::encode(serde_json::to_string(&self.0)?, buf)
    }
}

impl<'r, T: DeserializeOwned> Decode<'r, Any> for JsonText<T> {
    fn decode(value: <Any as sqlx::Database>::ValueRef<'r>) -> Result<Self, BoxDynError> {
        Ok(JsonText(Self::parse(<&str as Decode<'r, Any>>::decode(value)?)?))
    }
}

/// Seeds are at most `MAX_SEED` (2^53 - 1), so they fit the stores' signed 64-bit integers.
pub fn seed_i64(seed: u64) -> i64 {
    i64::try_from(seed).expect("seeds are at most MAX_SEED")
}
