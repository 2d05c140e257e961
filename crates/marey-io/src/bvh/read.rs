//! The BVH parser: a hand-written lexer over the file's bytes, an explicit stack for the joint tree
//! (no recursion, so no stack overflow on absurd nesting), and an allocation-free motion loop.

use std::path::Path;

use super::{Bvh, BvhJoint, Channel};
use crate::error::{count, Error, Result};

/// A cursor over the file's bytes that counts lines.
struct Lexer<'a> {
    s: &'a [u8],
    pos: usize,
    line: usize,
    path: &'a Path,
}

impl<'a> Lexer<'a> {
    fn skip_ws(&mut self) {
        while let Some(&b) = self.s.get(self.pos) {
            match b {
                b'\n' => self.line += 1,
                b' ' | b'\t' | b'\r' | 0x0b | 0x0c => {}
                _ => break,
            }
            self.pos += 1;
        }
    }

    /// The next whitespace-delimited token and its line, or `None` at the end of the file.
    fn token(&mut self) -> Option<(&'a [u8], usize)> {
        self.skip_ws();
        let start = self.pos;
        while let Some(&b) = self.s.get(self.pos) {
            if b.is_ascii_whitespace() || b == 0x0b {
                break;
            }
            self.pos += 1;
        }
        (self.pos > start).then(|| (&self.s[start..self.pos], self.line))
    }

    /// The rest of the current line, trimmed (joint names may contain spaces).
    fn rest_of_line(&mut self) -> &'a [u8] {
        let start = self.pos;
        while let Some(&b) = self.s.get(self.pos) {
            if b == b'\n' {
                break;
            }
            self.pos += 1;
        }
        self.s[start..self.pos].trim_ascii()
    }

    fn err(&self, line: usize, found: impl Into<String>, expected: impl Into<String>) -> Error {
        Error::Syntax {
            path: self.path.to_path_buf(),
            line,
            found: found.into(),
            expected: expected.into(),
        }
    }

    /// The next token, or an error saying what was expected instead of the end of the file.
    fn expect_token(&mut self, expected: &str) -> Result<(&'a [u8], usize)> {
        match self.token() {
            Some(t) => Ok(t),
            None => Err(self.err(self.line, "end of file", expected)),
        }
    }

    fn expect_keyword(&mut self, keyword: &str) -> Result<usize> {
        let (tok, line) = self.expect_token(&format!("`{keyword}`"))?;
        if tok.eq_ignore_ascii_case(keyword.as_bytes()) {
            Ok(line)
        } else {
            Err(self.err(line, quote(tok), format!("`{keyword}`")))
        }
    }

    fn number(&mut self, what: &str) -> Result<f64> {
        let (tok, line) = self.expect_token(what)?;
        parse_finite(tok).ok_or_else(|| self.err(line, quote(tok), what.to_string()))
    }

    /// `Frames:` or `Frame Time:`: the keyword words, a colon (glued or not), then a value that
    /// may also be glued to the colon (`Frames:120`).
    fn header_value(&mut self, words: &[&str]) -> Result<(&'a [u8], usize)> {
        let label = format!("`{}:`", words.join(" "));
        let last = words.len() - 1;
        for (i, w) in words.iter().enumerate() {
            let (tok, line) = self.expect_token(&label)?;
            if i < last {
                if !tok.eq_ignore_ascii_case(w.as_bytes()) {
                    return Err(self.err(line, quote(tok), label.clone()));
                }
                continue;
            }
            if tok.len() < w.len() || !tok[..w.len()].eq_ignore_ascii_case(w.as_bytes()) {
                return Err(self.err(line, quote(tok), label.clone()));
            }
            let mut rest = &tok[w.len()..];
            if rest.is_empty() {
                let (t, l) = self.expect_token(&label)?;
                if t != b":" && !t.starts_with(b":") {
                    return Err(self.err(l, quote(t), label.clone()));
                }
                rest = t;
            }
            if rest[0] != b':' {
                return Err(self.err(line, quote(tok), label.clone()));
            }
            let rest = &rest[1..];
            if !rest.is_empty() {
                return Ok((rest, line));
            }
        }
        self.expect_token(&format!("a value after {label}"))
    }
}

fn quote(tok: &[u8]) -> String {
    let s = String::from_utf8_lossy(tok);
    if s.chars().count() > 40 {
        format!("{:?}...", s.chars().take(40).collect::<String>())
    } else {
        format!("{s:?}")
    }
}

/// `str::parse::<f64>`, but `None` for non-UTF-8 text and for NaN or infinities.
#[inline]
fn parse_finite(tok: &[u8]) -> Option<f64> {
    let v = super::float::parse_bytes(tok)?;
    v.is_finite().then_some(v)
}

/// Byte classes of the motion section: 0 part of a value, 1 blank, 2 end of line.
static CLASS: [u8; 256] = {
    let mut t = [0u8; 256];
    t[b' ' as usize] = 1;
    t[b'\t' as usize] = 1;
    t[b'\r' as usize] = 1;
    t[0x0b] = 1;
    t[0x0c] = 1;
    t[b'\n' as usize] = 2;
    t
};

/// Parses BVH text. See [`Bvh`] for the accepted grammar.
pub(super) fn parse(bytes: &[u8], path: &Path) -> Result<Bvh> {
    let mut lx = Lexer {
        s: bytes,
        pos: 0,
        line: 1,
        path,
    };
    // A UTF-8 byte-order mark is tolerated.
    if bytes.starts_with(&[0xef, 0xbb, 0xbf]) {
        lx.pos = 3;
    }
    if bytes[lx.pos..].trim_ascii().is_empty() {
        return Err(lx.err(1, "an empty file", "`HIERARCHY` (a BVH file)"));
    }
    lx.expect_keyword("HIERARCHY")?;

    let mut joints: Vec<BvhJoint> = Vec::new();
    let mut has_offset: Vec<bool> = Vec::new();
    let mut stack: Vec<usize> = Vec::new();
    let mut channel_count = 0usize;

    loop {
        let Some(top) = stack.last().copied() else {
            // Between root hierarchies: another ROOT, or MOTION.
            let (tok, line) = lx.expect_token("`ROOT` or `MOTION`")?;
            if tok.eq_ignore_ascii_case(b"MOTION") {
                if joints.is_empty() {
                    return Err(lx.err(line, "`MOTION`", "`ROOT` (a hierarchy with a joint)"));
                }
                break;
            }
            if !tok.eq_ignore_ascii_case(b"ROOT") {
                return Err(lx.err(line, quote(tok), "`ROOT` or `MOTION`"));
            }
            open_joint(
                &mut lx,
                &mut joints,
                &mut has_offset,
                &mut stack,
                None,
                false,
            )?;
            continue;
        };
        let expected = if joints[top].end_site {
            "`OFFSET` or `}` (inside an End Site)"
        } else {
            "`OFFSET`, `CHANNELS`, `JOINT`, `End Site` or `}`"
        };
        let (tok, line) = lx.expect_token(expected)?;
        if tok.eq_ignore_ascii_case(b"OFFSET") {
            let mut o = [0.0; 3];
            for v in &mut o {
                *v = lx.number("a number (OFFSET has 3)")?;
            }
            joints[top].offset = o;
            has_offset[top] = true;
        } else if tok.eq_ignore_ascii_case(b"CHANNELS") {
            let (ntok, nline) = lx.expect_token("the number of channels")?;
            let n: usize = std::str::from_utf8(ntok)
                .ok()
                .and_then(|s| s.parse().ok())
                .filter(|&n| n <= 1024)
                .ok_or_else(|| lx.err(nline, quote(ntok), "the number of channels (0 to 1024)"))?;
            let mut chans = Vec::with_capacity(n);
            for k in 0..n {
                let what = format!(
                    "channel {} of {n} (Xposition, Yposition, Zposition, Xrotation, Yrotation or Zrotation)",
                    k + 1
                );
                let (ctok, cline) = lx.expect_token(&what)?;
                let c = Channel::from_name(ctok).ok_or_else(|| lx.err(cline, quote(ctok), what))?;
                chans.push(c);
            }
            let j = &mut joints[top];
            if !j.channels.is_empty() {
                return Err(lx.err(line, "a second `CHANNELS`", "one `CHANNELS` per joint"));
            }
            j.channels = chans;
            j.first_channel = channel_count;
            channel_count += n;
        } else if tok.eq_ignore_ascii_case(b"JOINT") && !joints[top].end_site {
            open_joint(
                &mut lx,
                &mut joints,
                &mut has_offset,
                &mut stack,
                Some(top),
                false,
            )?;
        } else if tok.eq_ignore_ascii_case(b"End") && !joints[top].end_site {
            let (site, sline) = lx.expect_token("`Site`")?;
            // `End Site {` with the brace on the same line is handled by open_joint.
            if !site.eq_ignore_ascii_case(b"Site") {
                return Err(lx.err(sline, quote(site), "`Site` (after `End`)"));
            }
            open_joint(
                &mut lx,
                &mut joints,
                &mut has_offset,
                &mut stack,
                Some(top),
                true,
            )?;
        } else if tok == b"}" {
            if !has_offset[top] {
                return Err(lx.err(
                    line,
                    "`}`",
                    format!(
                        "an OFFSET for joint {:?} before its closing brace",
                        joints[top].name
                    ),
                ));
            }
            stack.pop();
        } else {
            return Err(lx.err(line, quote(tok), expected));
        }
    }

    // MOTION section.
    let (ftok, fline) = lx.header_value(&["Frames"])?;
    let frame_count: usize = std::str::from_utf8(ftok)
        .ok()
        .and_then(|s| s.parse().ok())
        .ok_or_else(|| lx.err(fline, quote(ftok), "a frame count (a whole number)"))?;
    let (ttok, tline) = lx.header_value(&["Frame", "Time"])?;
    let frame_time = parse_finite(ttok)
        .filter(|&t| t > 0.0)
        .ok_or_else(|| lx.err(tline, quote(ttok), "a positive frame time in seconds"))?;
    // The rest of the header line must be empty.
    let rest = lx.rest_of_line();
    if !rest.is_empty() {
        return Err(lx.err(tline, quote(rest), "the end of the `Frame Time:` line"));
    }

    let mut warnings = Vec::new();
    let motion = parse_motion(&mut lx, frame_count, channel_count, &mut warnings)?;
    Ok(Bvh {
        joints,
        frame_time,
        frame_count,
        channel_count,
        motion,
        warnings,
    })
}

/// Reads a joint's name (or makes an End Site's), its `{`, and pushes it.
fn open_joint(
    lx: &mut Lexer<'_>,
    joints: &mut Vec<BvhJoint>,
    has_offset: &mut Vec<bool>,
    stack: &mut Vec<usize>,
    parent: Option<usize>,
    end_site: bool,
) -> Result<()> {
    let line = lx.line;
    let mut rest = lx.rest_of_line();
    let mut brace = false;
    if let Some(r) = rest.strip_suffix(b"{") {
        rest = r.trim_ascii();
        brace = true;
    }
    let name = if end_site {
        if !rest.is_empty() {
            return Err(lx.err(line, quote(rest), "`{` after `End Site`"));
        }
        format!("{}_end", joints[parent.unwrap_or(0)].name)
    } else {
        if rest.is_empty() {
            return Err(lx.err(line, "the end of the line", "a joint name"));
        }
        String::from_utf8_lossy(rest).into_owned()
    };
    if !brace {
        let (tok, tline) = lx.expect_token("`{`")?;
        if tok != b"{" {
            return Err(lx.err(tline, quote(tok), format!("`{{` to open joint {name:?}")));
        }
    }
    stack.push(joints.len());
    joints.push(BvhJoint {
        name,
        parent,
        offset: [0.0; 3],
        channels: Vec::new(),
        first_channel: 0,
        end_site,
    });
    has_offset.push(false);
    Ok(())
}

/// The frame lines: one frame per non-empty line, exactly `channel_count` numbers each.
fn parse_motion(
    lx: &mut Lexer<'_>,
    frame_count: usize,
    channel_count: usize,
    warnings: &mut Vec<String>,
) -> Result<Vec<f64>> {
    let s = lx.s;
    let mut pos = lx.pos;
    // Skip the newline that ends the `Frame Time:` line.
    if s.get(pos) == Some(&b'\n') {
        pos += 1;
        lx.line += 1;
    }
    let mut line = lx.line;
    let total = frame_count.checked_mul(channel_count).ok_or_else(|| {
        lx.err(
            line,
            count(frame_count, "frame"),
            "a frame count that fits in memory",
        )
    })?;
    // Every value takes at least two bytes (a digit and a separator): never reserve more than the
    // file can hold, whatever the header claims.
    let mut motion = Vec::with_capacity(total.min((s.len() - pos) / 2 + 1));
    let mut frame = 0usize;
    let n = s.len();
    let mut i = pos;
    // One pass over the bytes: values are pushed as they come; at each end of line the count is
    // checked (a frame per non-empty line).
    let mut before = 0usize;
    while frame < frame_count && i < n {
        let c = CLASS[s[i] as usize];
        if c == 1 {
            i += 1;
            continue;
        }
        if c == 2 {
            let got = motion.len() - before;
            if got != 0 || channel_count == 0 {
                if got != channel_count {
                    return Err(count_error(lx, line, got, channel_count, frame));
                }
                frame += 1;
                before = motion.len();
            }
            line += 1;
            i += 1;
            continue;
        }
        let k = motion.len() - before;
        if k >= channel_count {
            return Err(lx.err(
                line,
                format!("more than {}", count(channel_count, "value")),
                format!(
                    "{} on frame {} (the channels declared in HIERARCHY)",
                    count(channel_count, "value"),
                    frame + 1
                ),
            ));
        }
        // The common case in one pass: a plain decimal that ends where the token ends (the fast
        // path's values are finite). Anything else is the whole token through `parse_finite`.
        if let Some((v, end)) = super::float::parse_prefix(s, i) {
            if s.get(end).is_none_or(|&b| CLASS[b as usize] != 0) {
                motion.push(v);
                i = end;
                continue;
            }
        }
        let start = i;
        while i < n && CLASS[s[i] as usize] == 0 {
            i += 1;
        }
        let tok = &s[start..i];
        match parse_finite(tok) {
            Some(v) => motion.push(v),
            None => {
                return Err(lx.err(
                    line,
                    quote(tok),
                    format!("a finite number (channel {} of frame {})", k + 1, frame + 1),
                ))
            }
        }
    }
    // A last frame line without a line break.
    if frame < frame_count && i >= n {
        let got = motion.len() - before;
        if got != 0 {
            if got != channel_count {
                return Err(count_error(lx, line, got, channel_count, frame));
            }
            frame += 1;
            line += 1;
        }
    }
    let pos = i;
    if frame < frame_count && channel_count > 0 {
        return Err(lx.err(
            line.saturating_sub(1).max(1),
            format!("the end of the file after {}", count(frame, "frame")),
            format!("{} (as `Frames:` says)", count(frame_count, "frame")),
        ));
    }
    // Anything but whitespace after the declared frames is reported, not read.
    if pos < s.len() {
        let extra = s[pos..]
            .split(|&b| b == b'\n')
            .filter(|l| !l.trim_ascii().is_empty())
            .count();
        if extra > 0 {
            warnings.push(format!(
                "{}:{line}: {} after the {} declared by `Frames:` ignored",
                lx.path.display(),
                count(extra, "non-empty line"),
                count(frame_count, "frame")
            ));
        }
    }
    Ok(motion)
}

fn count_error(
    lx: &Lexer<'_>,
    line: usize,
    got: usize,
    channel_count: usize,
    frame: usize,
) -> Error {
    lx.err(
        line,
        count(got, "value"),
        format!(
            "{} on frame {} (the channels declared in HIERARCHY)",
            count(channel_count, "value"),
            frame + 1
        ),
    )
}
