//! Damaged bags through the real binary: a bag written with the recorder's writer (30 chunks),
//! then a corpus of corruptions of it: cut at many points, a bit flipped inside each kind of
//! record (header, metadata, schema, channel, chunk, message index, the summary's records,
//! footer), length fields broken. For each, `dragline bag-info` and `dragline replay` finish
//! within a time bound and never panic; one damaged chunk costs only its own messages, with or
//! without the summary section (counts compared with the undamaged bag's per-chunk counts),
//! and is named by its offset; replay says when the command messages were lost to damage. The
//! Python `mcap` package's chunk decoder confirms the per-chunk counts and which chunk is bad.
#![cfg(all(feature = "cli", feature = "node"))]

mod common;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use common::prereq;
use dragline::record::{BagReader, BagWarning, BagWriteOptions, BagWriter, TopicFilter, TopicInfo};
use serde_json::Value;

/// Longest a command may take on a damaged bag, s.
const TIME_BOUND_S: u64 = 20;
/// Chunks in the bag, and messages in each.
const CHUNKS: usize = 30;
const PER_CHUNK: u32 = 40;
const T0_NS: u64 = 1_765_550_000_000_000_000;
const CARRY: &str = "/dragline/carry_angle";
const DRAG_CMD: &str = "/dragline/drag_length_cmd";

fn float64(topic: &str) -> std::sync::Arc<TopicInfo> {
    TopicInfo::new(topic, "std_msgs/msg/Float64", "float64 data\n", "")
}

/// The corpus bag's chunk sizes, messages.
fn corpus_sizes() -> Vec<u32> {
    vec![PER_CHUNK; CHUNKS]
}

/// Writes the bag: a metadata record, then one chunk per entry of `sizes` with that many
/// messages, on `carry_angle`, except chunk `commands_in` which holds `drag_length_cmd`
/// messages only.
fn write_bag(path: &Path, sizes: &[u32], commands_in: Option<usize>) {
    let mut w = BagWriter::create(path, &BagWriteOptions::default()).expect("create bag");
    let entries = BTreeMap::from([("note".to_string(), "damage corpus".to_string())]);
    w.write_metadata("corpus", &entries).expect("metadata");
    let carry = w.add_topic(&float64(CARRY)).expect("topic");
    let mut seq = 0u32;
    for (c, &size) in sizes.iter().enumerate() {
        let ch = if commands_in == Some(c) {
            w.add_topic(&float64(DRAG_CMD)).expect("topic")
        } else {
            carry
        };
        for _ in 0..size {
            seq += 1;
            let mut cdr = vec![0u8, 1, 0, 0];
            cdr.extend_from_slice(&(1.0 + f64::from(seq) * 1e-3).to_le_bytes());
            let t = T0_NS + u64::from(seq) * 10_000_000;
            w.write(ch, seq, t, t, &cdr).expect("write");
        }
        w.flush().expect("flush");
    }
    w.finish().expect("finish");
}

/// One top-level record: where it starts, its opcode and its whole length (prefix included).
#[derive(Debug, Clone, Copy)]
struct Rec {
    offset: usize,
    opcode: u8,
    len: usize,
}

/// The file's top-level records, walked here independently of the reader.
fn records(bytes: &[u8]) -> Vec<Rec> {
    let mut out = Vec::new();
    let mut at = 8;
    while at + 9 <= bytes.len() - 8 {
        let opcode = bytes[at];
        let len = u64::from_le_bytes(bytes[at + 1..at + 9].try_into().expect("8 bytes")) as usize;
        out.push(Rec {
            offset: at,
            opcode,
            len: 9 + len,
        });
        at += 9 + len;
    }
    assert_eq!(
        at,
        bytes.len() - 8,
        "the undamaged bag's records tile the file"
    );
    out
}

const CHUNK: u8 = 0x06;
const MESSAGE_INDEX: u8 = 0x07;
const DATA_END: u8 = 0x0f;

/// Runs `dragline ARGS` with the time bound; panics (fails the test) on a timeout or a panic
/// of the binary. Returns the exit code and stdout + stderr.
fn run(args: &[&str]) -> (i32, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_dragline"))
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the dragline binary runs");
    let start = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().expect("wait") {
            break status;
        }
        if start.elapsed() > Duration::from_secs(TIME_BOUND_S) {
            let _ = child.kill();
            let _ = child.wait();
            panic!("dragline {args:?} took more than {TIME_BOUND_S} s: killed");
        }
        std::thread::sleep(Duration::from_millis(10));
    };
    let out = child.wait_with_output().expect("output");
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    let code = status.code().unwrap_or(-1);
    assert!(
        code != 101 && !text.contains("panicked"),
        "dragline {args:?} panicked:\n{text}"
    );
    assert!(code >= 0, "dragline {args:?} died of a signal:\n{text}");
    (code, text)
}

fn bag_info(path: &Path) -> (i32, String) {
    run(&["bag-info", path.to_str().expect("utf-8")])
}

fn replay(path: &Path) -> (i32, String) {
    run(&["replay", path.to_str().expect("utf-8")])
}

/// `Messages:` of a bag-info output.
fn messages_line(text: &str) -> u64 {
    text.lines()
        .find_map(|l| l.strip_prefix("Messages:"))
        .and_then(|v| v.trim().parse().ok())
        .unwrap_or_else(|| panic!("no Messages: line in\n{text}"))
}

/// No line of the output is there twice.
/// `bag-info` succeeded and named the damaged chunk at `offset` with its `lost` messages.
fn assert_damaged_chunk(code: i32, text: &str, offset: u64, lost: usize) {
    assert_eq!(code, 0, "{text}");
    assert!(
        text.contains(&format!("damaged chunk at byte {offset} (")),
        "{text}"
    );
    assert!(
        text.contains(&format!("its {lost} messages lost")),
        "{text}"
    );
}

fn assert_no_repeated_lines(text: &str) {
    let mut seen = std::collections::HashSet::new();
    for line in text.lines().filter(|l| !l.trim().is_empty()) {
        let warning = line.trim_start_matches("Warnings:").trim();
        assert!(seen.insert(warning), "line repeated: {line}\n{text}");
    }
}

struct Fixture {
    _dir: tempfile::TempDir,
    dir: PathBuf,
    bag: PathBuf,
    bytes: Vec<u8>,
    recs: Vec<Rec>,
}

impl Fixture {
    fn new(sizes: &[u32], commands_in: Option<usize>) -> Fixture {
        let dir = tempfile::tempdir().expect("tempdir");
        let bag = dir.path().join("good.mcap");
        write_bag(&bag, sizes, commands_in);
        let bytes = std::fs::read(&bag).expect("read");
        let recs = records(&bytes);
        assert_eq!(message_chunks(&recs).count(), sizes.len(), "{recs:?}");
        // Each topic's schema and channel records sit in a chunk of their own.
        let topics = 1 + usize::from(commands_in.is_some());
        let all = recs.iter().filter(|r| r.opcode == CHUNK).count();
        assert_eq!(all, sizes.len() + topics, "{recs:?}");
        Fixture {
            dir: dir.path().to_path_buf(),
            _dir: dir,
            bag,
            bytes,
            recs,
        }
    }

    /// The `k`th chunk that holds messages.
    fn chunk(&self, k: usize) -> Rec {
        message_chunks(&self.recs).nth(k).expect("chunk")
    }

    fn first(&self, opcode: u8) -> Rec {
        *self
            .recs
            .iter()
            .find(|r| r.opcode == opcode)
            .unwrap_or_else(|| panic!("no record {opcode:#04x}"))
    }

    /// The bag with `edit` applied, written as `name`.
    fn variant(&self, name: &str, edit: impl FnOnce(&mut Vec<u8>)) -> PathBuf {
        let mut b = self.bytes.clone();
        edit(&mut b);
        let path = self.dir.join(name);
        std::fs::write(&path, b).expect("write variant");
        path
    }

    /// Cut just before the data end record: what a killed writer leaves (no summary).
    fn data_end(&self) -> usize {
        self.first(DATA_END).offset
    }
}

/// The chunks that hold messages: each is followed by its message index records (a chunk of
/// schema and channel records only has none).
fn message_chunks(recs: &[Rec]) -> impl Iterator<Item = Rec> + '_ {
    recs.windows(2)
        .filter(|w| w[0].opcode == CHUNK && w[1].opcode == MESSAGE_INDEX)
        .map(|w| w[0])
}

/// A change made to the bag's bytes.
type Edit<'a> = dyn Fn(&mut Vec<u8>) + 'a;

fn flip(b: &mut [u8], at: usize) {
    b[at] ^= 0x10;
}

#[test]
fn every_corruption_finishes_in_time_without_a_panic() {
    let f = Fixture::new(&corpus_sizes(), Some(3));
    let n = f.bytes.len();
    let mut corpus: Vec<(String, PathBuf)> = Vec::new();
    let mut cuts = vec![0, 4, 8, 12, 17, 30, n / 3, n / 2, n - 30, n - 9, n - 1];
    cuts.push(f.data_end());
    let c1 = f.chunk(1);
    cuts.extend([
        c1.offset,
        c1.offset + 5,
        c1.offset + c1.len / 2,
        c1.offset + c1.len,
    ]);
    let mi = f.first(MESSAGE_INDEX);
    cuts.push(mi.offset + mi.len / 2);
    for cut in cuts {
        let name = format!("cut_{cut}.mcap");
        corpus.push((name.clone(), f.variant(&name, |b| b.truncate(cut))));
    }
    // A bit flip in the middle of the body of the first record of every kind, and in the
    // middle of the last chunk.
    let mut kinds: Vec<u8> = f.recs.iter().map(|r| r.opcode).collect();
    kinds.sort_unstable();
    kinds.dedup();
    let mut targets: Vec<(String, Rec)> = kinds
        .iter()
        .map(|&k| (format!("op{k:02x}"), f.first(k)))
        .collect();
    targets.push(("last_chunk".into(), f.chunk(CHUNKS - 1)));
    for (what, r) in &targets {
        let body = r.offset + 9 + (r.len - 9) / 2;
        let name = format!("flip_{what}_body.mcap");
        corpus.push((name.clone(), f.variant(&name, |b| flip(b, body))));
        // Length fields: one bit up (a little too long), the top byte set (far past the end).
        let name = format!("flip_{what}_len.mcap");
        corpus.push((name.clone(), f.variant(&name, |b| flip(b, r.offset + 1))));
        let name = format!("huge_{what}_len.mcap");
        corpus.push((name.clone(), f.variant(&name, |b| b[r.offset + 8] = 0x7f)));
        let name = format!("opcode_{what}.mcap");
        corpus.push((name.clone(), f.variant(&name, |b| b[r.offset] = 0x55)));
    }
    // The magic, the footer, the end magic.
    corpus.push(("magic.mcap".into(), f.variant("magic.mcap", |b| flip(b, 3))));
    corpus.push((
        "end_magic.mcap".into(),
        f.variant("end_magic.mcap", |b| flip(b, n - 3)),
    ));
    // Every chunk of the summary-less file damaged at once.
    let all = f.variant("all_chunks.mcap", |b| {
        b.truncate(f.data_end());
        for r in f.recs.iter().filter(|r| r.opcode == CHUNK) {
            flip(b, r.offset + r.len / 2);
        }
    });
    corpus.push(("all_chunks.mcap".into(), all));

    let start = Instant::now();
    let mut worst = Duration::ZERO;
    for (name, path) in &corpus {
        let t = Instant::now();
        let (code, text) = bag_info(path);
        assert!(
            matches!(code, 0 | 2),
            "{name}: bag-info exit {code}\n{text}"
        );
        assert_no_repeated_lines(&text);
        let (code, text) = replay(path);
        assert!(
            code != 0,
            "{name}: replay of a bag without states succeeded\n{text}"
        );
        worst = worst.max(t.elapsed());
    }
    println!(
        "{} corrupted bags, bag-info and replay each: {:.1} s in all, worst {:.2} s",
        corpus.len(),
        start.elapsed().as_secs_f64(),
        worst.as_secs_f64()
    );
}

/// Messages per chunk of the undamaged bag, from the summary's chunk indexes (mcap crate):
/// the chunks that hold messages, not those of schema and channel records only.
fn per_chunk_counts(bytes: &[u8]) -> Vec<(u64, usize)> {
    let summary = mcap::Summary::read(bytes)
        .expect("summary")
        .expect("has a summary");
    summary
        .chunk_indexes
        .iter()
        .filter(|c| c.message_index_length > 0)
        .map(|c| {
            let n = summary
                .stream_chunk(bytes, c)
                .expect("chunk")
                .filter(|m| m.is_ok())
                .count();
            (c.chunk_start_offset, n)
        })
        .collect()
}

/// The Python `mcap` package's view of `path`'s chunks; `None` when it is missing and the run
/// allows skipping.
fn python_chunks(path: &Path) -> Option<Value> {
    if !prereq::mcap_python("bag_damage") {
        return None;
    }
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/python/bag_damage_check.py");
    let out = Command::new("python3")
        .arg(&script)
        .arg(path)
        .output()
        .expect("python3 runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: Value = serde_json::from_slice(&out.stdout).expect("JSON");
    assert!(v.get("missing").is_none(), "{v}");
    Some(v)
}

#[test]
fn one_flipped_chunk_loses_only_its_own_messages_with_or_without_the_summary() {
    let f = Fixture::new(&corpus_sizes(), None);
    let counts = per_chunk_counts(&f.bytes);
    let total: usize = counts.iter().map(|c| c.1).sum();
    assert_eq!(total, CHUNKS * PER_CHUNK as usize);
    let (code, text) = bag_info(&f.bag);
    assert_eq!(code, 0, "{text}");
    assert_eq!(messages_line(&text), total as u64);
    assert!(!text.contains("Warnings:"), "{text}");

    for k in [0, 2, CHUNKS / 2, CHUNKS - 1] {
        let c = f.chunk(k);
        let (offset, lost) = counts[k];
        assert_eq!(offset as usize, c.offset);
        let flipped = f.variant(&format!("chunk{k}.mcap"), |b| flip(b, c.offset + c.len / 2));

        if let Some(py) = python_chunks(&flipped) {
            let chunks = py["chunks"].as_array().expect("chunks");
            for ch in chunks {
                let at = ch["offset"].as_u64().expect("offset");
                match counts.iter().position(|c| c.0 == at) {
                    Some(i) => {
                        assert_eq!(ch["ok"], i != k, "python on chunk {i}: {ch}");
                        if i != k {
                            assert_eq!(ch["messages"], counts[i].1, "{ch}");
                        }
                    }
                    // A chunk of schema and channel records: intact, no messages.
                    None => assert!(ch["ok"] == true && ch["messages"] == 0, "{ch}"),
                }
            }
            assert_eq!(chunks.len(), counts.len() + 1, "{py}");
        }

        // The summary intact: every chunk's CRC is checked anyway.
        let (code, text) = bag_info(&flipped);
        println!("{text}");
        assert_damaged_chunk(code, &text, offset, lost);
        assert_eq!(messages_line(&text), (total - lost) as u64, "{text}");
        assert!(
            text.contains(&format!(
                "{lost} of the {total} messages the summary counts"
            )),
            "{text}"
        );
        assert_no_repeated_lines(&text);

        // No summary (as after kill -9): the chunk's messages only, the first chunk's too:
        // the channel records sit in a chunk of their own, so no damaged message chunk takes
        // them with it (before, a flip in chunk 0 lost all 1,200 messages).
        let cut = f.variant(&format!("chunk{k}_cut.mcap"), |b| {
            flip(b, c.offset + c.len / 2);
            b.truncate(f.data_end());
        });
        let (code, text) = bag_info(&cut);
        println!("{text}");
        assert_damaged_chunk(code, &text, offset, lost);
        assert_no_repeated_lines(&text);
        assert_eq!(messages_line(&text), (total - lost) as u64, "{text}");
    }
}

#[test]
fn broken_length_fields_resynchronise_on_the_next_chunk() {
    let f = Fixture::new(&corpus_sizes(), None);
    let counts = per_chunk_counts(&f.bytes);
    let total: usize = counts.iter().map(|c| c.1).sum();
    let k = 4;
    let c = f.chunk(k);
    let mi = *f
        .recs
        .iter()
        .find(|r| r.opcode == MESSAGE_INDEX && r.offset > c.offset)
        .expect("its message index");
    let body = c.offset + c.len / 2;
    let cases: [(&str, Box<Edit<'_>>, usize); 5] = [
        // The chunk's record length far past the end: the chunk is read by the lengths
        // inside it (its CRC checks out), nothing is lost.
        (
            "chunk_len",
            Box::new(|b: &mut Vec<u8>| b[c.offset + 8] = 0x7f),
            0,
        ),
        // 4 KiB more in the chunk's length (inside the file): the same.
        (
            "chunk_len_bit",
            Box::new(|b: &mut Vec<u8>| flip(b, c.offset + 2)),
            0,
        ),
        // Length and content damaged: the chunk is lost, the next one is found.
        (
            "chunk_len_and_body",
            Box::new(move |b: &mut Vec<u8>| {
                flip(b, c.offset + 2);
                flip(b, body);
            }),
            counts[k].1,
        ),
        // A message index's length broken: nothing lost, the next chunk is found.
        (
            "index_len",
            Box::new(|b: &mut Vec<u8>| b[mi.offset + 8] = 0x7f),
            0,
        ),
        // A message index's opcode broken.
        (
            "index_opcode",
            Box::new(|b: &mut Vec<u8>| b[mi.offset] = 0x55),
            0,
        ),
    ];
    for (name, edit, lost) in cases {
        let path = f.variant(&format!("{name}.mcap"), |b| {
            edit(b);
            b.truncate(f.data_end());
        });
        let (code, text) = bag_info(&path);
        println!("{name}:\n{text}");
        assert_eq!(code, 0, "{text}");
        assert_eq!(
            messages_line(&text),
            (total - lost) as u64,
            "{name}: {text}"
        );
        assert!(text.contains("damaged"), "{name}: {text}");
        assert_no_repeated_lines(&text);
    }
}

#[test]
fn with_the_summary_a_skipped_chunk_is_named_with_its_messages() {
    let f = Fixture::new(&corpus_sizes(), None);
    let k = 6;
    let c = f.chunk(k);
    // The chunk's opcode broken: the record cannot be framed, the search skips past it, and the
    // summary's chunk index says which chunk was in the skipped bytes and what it held.
    let path = f.variant("skipped.mcap", |b| b[c.offset] = 0x55);
    let (code, text) = bag_info(&path);
    println!("{text}");
    assert_eq!(code, 0, "{text}");
    assert!(
        text.contains(&format!(
            "damaged record at byte {} (unknown opcode 0x55)",
            c.offset
        )),
        "{text}"
    );
    assert!(
        text.contains(&format!("damaged chunk at byte {} (not read", c.offset)),
        "{text}"
    );
    assert!(
        text.contains(&format!("its {PER_CHUNK} messages lost")),
        "{text}"
    );
    assert_eq!(
        messages_line(&text),
        u64::from(PER_CHUNK) * (CHUNKS as u64 - 1),
        "{text}"
    );
    assert_no_repeated_lines(&text);
}

#[test]
fn replay_says_the_command_messages_were_lost_to_damage() {
    let k = 3;
    let f = Fixture::new(&corpus_sizes(), Some(k));
    let c = f.chunk(k);
    let flipped = f.variant("commands_lost.mcap", |b| flip(b, c.offset + c.len / 2));
    let (code, text) = bag_info(&flipped);
    println!("{text}");
    assert!(
        text.contains(&format!(
            "Topic: {DRAG_CMD} | Type: std_msgs/msg/Float64 | Count: 0 ({PER_CHUNK} lost)"
        )),
        "{text}"
    );
    assert_eq!(code, 0);
    let (code, text) = replay(&flipped);
    println!("{text}");
    assert_eq!(code, 2, "{text}");
    assert!(!text.contains("no command and no state messages"), "{text}");
    assert!(
        text.contains(&format!("{DRAG_CMD}: {PER_CHUNK} messages lost")),
        "{text}"
    );
    assert!(text.contains(&format!("at byte {}", c.offset)), "{text}");

    // Without the summary too: the command topic's channel record is in a chunk of its own,
    // so the topic is still named, and its messages counted lost once (the reader's two
    // passes both see the damaged chunk; it was "80 messages lost" before).
    let cut = f.variant("commands_lost_cut.mcap", |b| {
        flip(b, c.offset + c.len / 2);
        b.truncate(f.data_end());
    });
    let (code, text) = replay(&cut);
    println!("{text}");
    assert_eq!(code, 2, "{text}");
    assert!(
        text.contains(&format!("the bag lists the node's topics ({DRAG_CMD})")),
        "{text}"
    );
    assert!(
        text.contains(&format!(
            "1 damaged chunk or record (at byte {}), {PER_CHUNK} messages lost",
            c.offset
        )),
        "{text}"
    );

    // The undamaged bag has its commands but no states: the usual refusal, no damage named.
    let (code, text) = replay(&f.bag);
    assert_eq!(code, 2, "{text}");
    assert!(
        text.contains("command messages but no recorded equilibrium"),
        "{text}"
    );
    assert!(!text.contains("damage"), "{text}");
}

#[test]
fn a_probe_sized_bag_keeps_46_of_its_47_chunks() {
    // 47 chunks, 71 078 messages: the bag of the report that found the problem.
    let mut sizes = vec![1512u32; 47];
    sizes[46] = 1526;
    let f = Fixture::new(&sizes, None);
    let total: u64 = sizes.iter().map(|&n| u64::from(n)).sum();
    assert_eq!(total, 71_078);
    let c = f.chunk(2);
    let flipped = f.variant("probe.mcap", |b| flip(b, c.offset + c.len / 2));
    let cut = f.variant("probe_cut.mcap", |b| {
        flip(b, c.offset + c.len / 2);
        b.truncate(f.data_end());
    });
    for path in [&flipped, &cut] {
        let t = Instant::now();
        let (code, text) = bag_info(path);
        let info_s = t.elapsed().as_secs_f64();
        let t = Instant::now();
        let (replay_code, replay_text) = replay(path);
        let replay_s = t.elapsed().as_secs_f64();
        println!("{text}bag-info {info_s:.2} s; replay (exit {replay_code}) {replay_s:.2} s\n{replay_text}");
        assert_eq!(code, 0, "{text}");
        assert_eq!(messages_line(&text), total - 1512, "{text}");
        assert!(
            text.contains(&format!("damaged chunk at byte {} (", c.offset)),
            "{text}"
        );
        assert!(text.contains("its 1512 messages lost"), "{text}");
        assert_no_repeated_lines(&text);
    }
}

/// The sequence numbers `BagReader::messages` yields for `path`, and its warnings.
fn read_sequences(path: &Path) -> (Vec<u32>, Vec<BagWarning>) {
    let reader = BagReader::open(path).expect("opens");
    let mut messages = reader.messages(&TopicFilter::all()).expect("messages");
    let seqs = messages.by_ref().map(|m| m.sequence).collect();
    (seqs, messages.warnings().to_vec())
}

#[test]
fn the_message_iterator_yields_every_message_of_the_intact_chunks() {
    let f = Fixture::new(&corpus_sizes(), None);
    let (all, warnings) = read_sequences(&f.bag);
    assert!(warnings.is_empty(), "{warnings:?}");
    assert_eq!(all.len(), CHUNKS * PER_CHUNK as usize);
    let k = 7;
    let c = f.chunk(k);
    // Chunk k holds sequences k * PER_CHUNK + 1 ..= (k + 1) * PER_CHUNK.
    let expected: Vec<u32> = all
        .iter()
        .copied()
        .filter(|s| (s - 1) / PER_CHUNK != k as u32)
        .collect();
    let flipped = f.variant("iter.mcap", |b| flip(b, c.offset + c.len / 2));
    let cut = f.variant("iter_cut.mcap", |b| {
        flip(b, c.offset + c.len / 2);
        b.truncate(f.data_end());
    });
    let opcode = f.variant("iter_opcode.mcap", |b| {
        b[c.offset] = 0x55;
        b.truncate(f.data_end());
    });
    for path in [&flipped, &cut, &opcode] {
        let (seqs, warnings) = read_sequences(path);
        assert_eq!(seqs, expected, "{path:?}: {warnings:?}");
        assert!(
            warnings
                .iter()
                .any(|w| w.damage_offset_bytes() == Some(c.offset as u64)),
            "{path:?}: {warnings:?}"
        );
    }
}

#[test]
fn random_flips_and_cuts_never_panic_the_reader() {
    let f = Fixture::new(&corpus_sizes(), Some(5));
    let n = f.bytes.len();
    // A fixed linear congruential sequence: the same corpus every run.
    let mut state = 0x2545_f491_4f6c_dd1du64;
    let mut next = move |below: usize| {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        ((state >> 33) as usize) % below
    };
    let start = Instant::now();
    let total = CHUNKS * PER_CHUNK as usize;
    let mut min_read = total;
    for i in 0..400 {
        let path = f.variant("random.mcap", |b| {
            for _ in 0..1 + i % 3 {
                let at = next(n);
                b[at] ^= 1 << next(8);
            }
            if i % 4 == 3 {
                b.truncate(next(n));
            }
        });
        let Ok(reader) = BagReader::open(&path) else {
            continue;
        };
        let info = reader.info().expect("info");
        let mut messages = reader.messages(&TopicFilter::all()).expect("messages");
        let read = messages.by_ref().count();
        assert!(read <= total);
        if i % 4 != 3 && info.complete {
            // Up to three flipped bits with the summary intact: at most three chunks lost.
            assert!(
                read >= total - 3 * PER_CHUNK as usize,
                "{i}: {read} read: {:?}",
                messages.warnings()
            );
        }
        min_read = min_read.min(read);
    }
    println!(
        "400 randomly damaged bags read in {:.2} s (fewest messages read: {min_read})",
        start.elapsed().as_secs_f64()
    );
}
