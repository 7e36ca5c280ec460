//! A [`Communicator`] between threads of one process: each "rank" is a thread, messages
//! go through channels. It lets the ordinary test suite run distributed simulations
//! without an MPI library (`tests/decomposed.rs`).

use std::sync::Mutex;
use std::sync::mpsc::{Receiver, RecvTimeoutError, Sender, channel};
use std::time::Duration;

use solidfluid::parallel::{Communicator, Neighbour};

/// What a message is for: matched with the sender's rank, in the order sent.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Tag {
    Upward,
    Downward,
    AllGather,
    Gather,
    Scatter,
}

#[derive(Debug)]
struct Message {
    from: usize,
    tag: Tag,
    bytes: Vec<u8>,
}

#[derive(Debug)]
struct Inbox {
    receiver: Receiver<Message>,
    /// Messages received before they were asked for.
    early: Vec<Message>,
}

/// One rank of a group made by [`InProcess::group`].
#[derive(Debug)]
pub struct InProcess {
    rank: usize,
    senders: Vec<Sender<Message>>,
    inbox: Mutex<Inbox>,
}

/// A rank that waits this long for a message panics (a test that would hang fails).
const PATIENCE: Duration = Duration::from_secs(120);

impl InProcess {
    /// `size` ranks, to be moved one to each thread.
    pub fn group(size: usize) -> Vec<InProcess> {
        let (senders, receivers): (Vec<_>, Vec<_>) = (0..size).map(|_| channel()).unzip();
        receivers
            .into_iter()
            .enumerate()
            .map(|(rank, receiver)| InProcess {
                rank,
                senders: senders.clone(),
                inbox: Mutex::new(Inbox {
                    receiver,
                    early: Vec::new(),
                }),
            })
            .collect()
    }

    fn send(&self, to: usize, tag: Tag, bytes: Vec<u8>) {
        let message = Message {
            from: self.rank,
            tag,
            bytes,
        };
        self.senders[to]
            .send(message)
            .expect("the rank's thread is alive");
    }

    fn receive(&self, from: usize, tag: Tag) -> Vec<u8> {
        let mut inbox = self.inbox.lock().expect("inbox lock");
        if let Some(k) = inbox
            .early
            .iter()
            .position(|m| m.from == from && m.tag == tag)
        {
            return inbox.early.remove(k).bytes;
        }
        loop {
            match inbox.receiver.recv_timeout(PATIENCE) {
                Ok(m) if m.from == from && m.tag == tag => return m.bytes,
                Ok(m) => inbox.early.push(m),
                Err(RecvTimeoutError::Timeout) => {
                    panic!(
                        "rank {} waited {PATIENCE:?} for {tag:?} from {from}",
                        self.rank
                    )
                }
                Err(RecvTimeoutError::Disconnected) => panic!("the other ranks are gone"),
            }
        }
    }
}

fn to_bytes(values: &[f64]) -> Vec<u8> {
    values.iter().flat_map(|v| v.to_le_bytes()).collect()
}

fn to_values(bytes: &[u8]) -> Vec<f64> {
    bytes
        .chunks_exact(8)
        .map(|b| f64::from_le_bytes(b.try_into().expect("8 bytes")))
        .collect()
}

impl Communicator for InProcess {
    fn rank(&self) -> usize {
        self.rank
    }

    fn size(&self) -> usize {
        self.senders.len()
    }

    fn exchange(&self, below: Option<Neighbour<'_>>, above: Option<Neighbour<'_>>) {
        let mut sides = [
            (below, Tag::Downward, Tag::Upward),
            (above, Tag::Upward, Tag::Downward),
        ];
        for (side, send_tag, _) in &sides {
            if let Some(n) = side {
                self.send(n.rank, *send_tag, to_bytes(n.send));
            }
        }
        for (side, _, receive_tag) in &mut sides {
            if let Some(n) = side {
                let values = to_values(&self.receive(n.rank, *receive_tag));
                n.receive.copy_from_slice(&values);
            }
        }
    }

    fn all_gather(&self, bytes: &[u8]) -> Vec<Vec<u8>> {
        for to in (0..self.size()).filter(|&r| r != self.rank) {
            self.send(to, Tag::AllGather, bytes.to_vec());
        }
        (0..self.size())
            .map(|from| match from == self.rank {
                true => bytes.to_vec(),
                false => self.receive(from, Tag::AllGather),
            })
            .collect()
    }

    fn gather(&self, values: &[f64]) -> Option<Vec<f64>> {
        if self.rank != 0 {
            self.send(0, Tag::Gather, to_bytes(values));
            return None;
        }
        let mut all = values.to_vec();
        for from in 1..self.size() {
            all.extend(to_values(&self.receive(from, Tag::Gather)));
        }
        Some(all)
    }

    fn scatter(&self, values: Option<&[f64]>, counts: &[usize]) -> Vec<f64> {
        if self.rank != 0 {
            return to_values(&self.receive(0, Tag::Scatter));
        }
        let values = values.expect("rank 0 scatters its values");
        let mut start = counts[0];
        for (to, &n) in counts.iter().enumerate().skip(1) {
            self.send(to, Tag::Scatter, to_bytes(&values[start..start + n]));
            start += n;
        }
        values[..counts[0]].to_vec()
    }
}
