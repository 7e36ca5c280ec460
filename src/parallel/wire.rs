//! Errors sent between ranks, so that every rank of a distributed run returns the same
//! error: a compact binary form of [`Error`] and the agreement on which error wins.

use std::borrow::Cow;
use std::path::PathBuf;

use super::Communicator;
use crate::{Error, StateError};

/// The error all ranks return, or `None` if no rank failed. Each rank gives its own
/// failure, if any, with a `key` that orders failures (the cell's place in the sweep
/// order, so that the winner is the error a single-rank run reports); the failure with
/// the smallest `(key, rank)` wins. Collective.
pub(crate) fn agree(comm: &dyn Communicator, local: Option<(u64, &Error)>) -> Option<Error> {
    let mine = match local {
        None => Vec::new(),
        Some((key, e)) => {
            let mut w = key.to_le_bytes().to_vec();
            encode(e, &mut w);
            w
        }
    };
    let all = comm.all_gather(&mine);
    let (rank, bytes) = all
        .iter()
        .enumerate()
        .filter(|(_, b)| b.len() >= 8)
        .min_by_key(|(r, b)| (key_of(b), *r))?;
    Some(decode(&bytes[8..]).unwrap_or_else(|| {
        Error::Io(std::io::Error::other(format!(
            "rank {rank} failed with an error that could not be decoded"
        )))
    }))
}

fn key_of(bytes: &[u8]) -> u64 {
    let mut k = [0; 8];
    k.copy_from_slice(&bytes[..8]);
    u64::from_le_bytes(k)
}

fn put_str(w: &mut Vec<u8>, s: &str) {
    w.extend_from_slice(&(s.len() as u64).to_le_bytes());
    w.extend_from_slice(s.as_bytes());
}

fn put_u64(w: &mut Vec<u8>, v: u64) {
    w.extend_from_slice(&v.to_le_bytes());
}

/// `e` appended to `w`. The variants the driver's collective calls produce keep every
/// field; any other becomes an [`Error::Io`] with its message.
fn encode(e: &Error, w: &mut Vec<u8>) {
    match e {
        Error::InvalidParameter {
            parameter,
            value,
            reason,
        } => {
            w.push(0);
            for s in [parameter, value, reason] {
                put_str(w, s);
            }
        }
        Error::NonPhysicalState(s) => {
            w.push(1);
            put_str(w, &s.variable);
            put_u64(w, s.value.to_bits());
            put_str(w, &s.reason);
            let cell = s.cell.as_deref().unwrap_or(&[]);
            w.push(u8::from(s.cell.is_some()));
            put_u64(w, cell.len() as u64);
            for &c in cell {
                put_u64(w, c as u64);
            }
            w.push(u8::from(s.time.is_some()));
            put_u64(w, s.time.unwrap_or(0.0).to_bits());
            w.push(u8::from(s.rank.is_some()));
            put_u64(w, s.rank.unwrap_or(0) as u64);
        }
        Error::Checkpoint { path, reason } => {
            w.push(2);
            put_str(w, &path.to_string_lossy());
            put_str(w, reason);
        }
        Error::Io(io) => {
            w.push(3);
            put_str(w, &io.to_string());
        }
        other => {
            w.push(3);
            put_str(w, &other.to_string());
        }
    }
}

/// Reads what [`encode`] wrote.
struct Reader<'a>(&'a [u8]);

impl Reader<'_> {
    fn bytes(&mut self, n: usize) -> Option<&[u8]> {
        if self.0.len() < n {
            return None;
        }
        let (head, rest) = self.0.split_at(n);
        self.0 = rest;
        Some(head)
    }

    fn u8(&mut self) -> Option<u8> {
        self.bytes(1).map(|b| b[0])
    }

    fn u64(&mut self) -> Option<u64> {
        let mut a = [0; 8];
        a.copy_from_slice(self.bytes(8)?);
        Some(u64::from_le_bytes(a))
    }

    fn usize(&mut self) -> Option<usize> {
        usize::try_from(self.u64()?).ok()
    }

    fn string(&mut self) -> Option<String> {
        let n = self.usize()?;
        String::from_utf8(self.bytes(n)?.to_vec()).ok()
    }

    fn optional<V>(&mut self, value: impl FnOnce(&mut Self) -> Option<V>) -> Option<Option<V>> {
        let present = self.u8()? == 1;
        let v = value(self)?;
        Some(present.then_some(v))
    }
}

fn decode(bytes: &[u8]) -> Option<Error> {
    let mut r = Reader(bytes);
    let e = match r.u8()? {
        0 => Error::InvalidParameter {
            parameter: r.string()?,
            value: r.string()?,
            reason: r.string()?,
        },
        1 => {
            let variable = r.string()?;
            let value = f64::from_bits(r.u64()?);
            let reason = r.string()?;
            let cell = r.optional(|r| {
                let n = r.usize()?;
                (0..n).map(|_| r.usize()).collect::<Option<Vec<_>>>()
            })?;
            let time = r.optional(|r| r.u64().map(f64::from_bits))?;
            let rank = r.optional(Reader::usize)?;
            Error::NonPhysicalState(StateError {
                variable: Cow::Owned(variable),
                value,
                reason: Cow::Owned(reason),
                cell,
                time,
                rank,
            })
        }
        2 => Error::Checkpoint {
            path: PathBuf::from(r.string()?),
            reason: r.string()?,
        },
        3 => Error::Io(std::io::Error::other(r.string()?)),
        _ => return None,
    };
    Some(e)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn round_trip(e: &Error) -> Error {
        let mut w = Vec::new();
        encode(e, &mut w);
        decode(&w).expect("decodes")
    }

    #[test]
    fn state_errors_keep_every_field() {
        let e = StateError::new("pressure", -3.5, "must be positive")
            .at_cell(&[4, 7])
            .at_time(1.25e-6)
            .at_rank(1);
        match round_trip(&Error::NonPhysicalState(e.clone())) {
            Error::NonPhysicalState(back) => assert_eq!(back, e),
            other => panic!("wrong variant: {other}"),
        }
        let bare = StateError::new("det G", f64::NAN, "invalid");
        match round_trip(&Error::NonPhysicalState(bare.clone())) {
            Error::NonPhysicalState(back) => {
                assert_eq!(back.to_string(), bare.to_string());
                assert_eq!((back.cell, back.time, back.rank), (None, None, None));
            }
            other => panic!("wrong variant: {other}"),
        }
    }

    #[test]
    fn parameter_checkpoint_and_other_errors_keep_their_message() {
        for e in [
            Error::invalid_parameter("cfl", 2.0, "must lie in (0, 1]"),
            Error::Checkpoint {
                path: PathBuf::from("run/a.ckpt"),
                reason: "truncated".into(),
            },
            Error::Io(std::io::Error::other("disk full")),
        ] {
            assert_eq!(round_trip(&e).to_string(), e.to_string());
        }
        assert!(decode(&[9]).is_none());
        assert!(decode(&[1, 2]).is_none());
    }
}
