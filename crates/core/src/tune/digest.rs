//! SHA-256, waylay's one digest: a tuning problem's fingerprint and a checkpoint's seal here,
//! and the command line's output manifests and campaign fingerprints.

use core::fmt::Write as _;
use sha2::{Digest, Sha256};
use std::string::String;

/// A SHA-256 being computed, fed with bytes or with formatted text (`write!`).
#[derive(Default)]
pub struct Hasher(Sha256);

impl Hasher {
    /// Feeds `bytes`.
    pub fn update(&mut self, bytes: &[u8]) {
        self.0.update(bytes);
    }

    /// The digest, as 64 lowercase hexadecimal digits.
    pub fn finish(self) -> String {
        self.0.finalize().iter().fold(String::with_capacity(64), |mut s, b| {
            let _ = write!(s, "{b:02x}");
            s
        })
    }
}

impl core::fmt::Write for Hasher {
    fn write_str(&mut self, s: &str) -> core::fmt::Result {
        self.update(s.as_bytes());
        Ok(())
    }
}

/// The SHA-256 of `bytes`, as 64 lowercase hexadecimal digits.
pub fn sha256_hex(bytes: &[u8]) -> String {
    let mut h = Hasher::default();
    h.update(bytes);
    h.finish()
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_digest_of_known_text() {
        // `printf abc | sha256sum`.
        assert_eq!(
            super::sha256_hex(b"abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
        );
    }
}
