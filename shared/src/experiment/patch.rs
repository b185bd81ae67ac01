//! JSON merge patch (RFC 7386): how a variant or a level states what it changes of the
//! setup. An object merges key by key, `null` removes a key, anything else replaces.

use serde_json::Value;

pub fn merge(target: &mut Value, patch: &Value) {
    let Value::Object(changes) = patch else {
        if !patch.is_null() {
            *target = patch.clone();
        }
        return;
    };
    if !target.is_object() {
        *target = Value::Object(Default::default());
    }
    let Value::Object(fields) = target else { unreachable!() };
    for (key, change) in changes {
        if change.is_null() {
            fields.remove(key);
        } else {
            merge(fields.entry(key.clone()).or_insert(Value::Null), change);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn merges_as_rfc_7386_says() {
        let mut doc = json!({"a": 1, "b": {"c": 2, "d": 3}, "e": [1, 2]});
        merge(&mut doc, &json!({"b": {"c": 5, "d": null}, "e": [9], "f": "new"}));
        assert_eq!(doc, json!({"a": 1, "b": {"c": 5}, "e": [9], "f": "new"}));
        let mut doc = json!({"a": 1});
        merge(&mut doc, &Value::Null);
        assert_eq!(doc, json!({"a": 1}), "no patch changes nothing");
    }
}
