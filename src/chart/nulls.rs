//! Reading back the numbers of a chart's JSON: serde_json writes a NaN (a diverged point's
//! pose) as `null`, and these read `null` as NaN again, so a chart read back is written out
//! byte for byte as it was (what `dragline chart-merge` relies on).

use serde::{Deserialize, Deserializer};

/// An `f64` that may have been written as `null` (NaN).
pub fn number<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
}

/// Three `f64`s, each of which may have been written as `null`.
pub fn numbers3<'de, D: Deserializer<'de>>(d: D) -> Result<[f64; 3], D::Error> {
    let v = <[Option<f64>; 3]>::deserialize(d)?;
    Ok(v.map(|x| x.unwrap_or(f64::NAN)))
}

#[cfg(test)]
mod tests {
    #[derive(serde::Deserialize, serde::Serialize)]
    struct P {
        #[serde(deserialize_with = "super::number")]
        a: f64,
        #[serde(deserialize_with = "super::numbers3")]
        b: [f64; 3],
    }

    #[test]
    fn nan_written_as_null_reads_back_and_writes_the_same() {
        let p = P {
            a: f64::NAN,
            b: [1.0, f64::NAN, 0.1 + 0.2],
        };
        let text = serde_json::to_string(&p).expect("write");
        assert_eq!(text, r#"{"a":null,"b":[1.0,null,0.30000000000000004]}"#);
        let back: P = serde_json::from_str(&text).expect("read");
        assert!(back.a.is_nan() && back.b[1].is_nan());
        assert_eq!(serde_json::to_string(&back).expect("write"), text);
    }
}
