//! A small XML reader for GPX: start and end tags (local names, prefixes dropped) with
//! their attributes and line, and text; the prolog, comments, CDATA, processing
//! instructions and a doctype skipped; the five named entities and numeric character
//! references decoded. Unknown elements are the caller's to skip, so a GPX 1.0 file with
//! `<speed>` in its points, or any extension, reads. Mismatched tags are an error naming
//! the line.

use crate::error::TrackError;

/// One piece of an XML document.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Event {
    /// `<name a="v">` (or `<name/>`, followed by its `End`): the local name, the
    /// attributes (local names) and the 1-based line.
    Start {
        name: String,
        attrs: Vec<(String, String)>,
        line: usize,
    },
    /// `</name>`.
    End { name: String },
    /// Text between tags, entities decoded.
    Text(String),
}

fn error(line: usize, what: &str) -> TrackError {
    TrackError::Gpx(format!("line {line}: {what}"))
}

/// The local part of a qualified name (`gpxtpx:speed` → `speed`).
fn local(name: &str) -> &str {
    name.rsplit_once(':').map_or(name, |(_, l)| l)
}

/// Decode `&amp;`, `&lt;`, `&gt;`, `&quot;`, `&apos;` and `&#…;` references.
fn decode(text: &str, line: usize) -> Result<String, TrackError> {
    if !text.contains('&') {
        return Ok(text.to_string());
    }
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(i) = rest.find('&') {
        out.push_str(&rest[..i]);
        let after = &rest[i + 1..];
        let Some(end) = after.find(';').filter(|&e| e <= 12) else {
            return Err(error(line, "an `&` that starts no entity (write `&amp;`)"));
        };
        let entity = &after[..end];
        let c = match entity {
            "amp" => '&',
            "lt" => '<',
            "gt" => '>',
            "quot" => '"',
            "apos" => '\'',
            e if e.starts_with("#x") || e.starts_with("#X") => u32::from_str_radix(&e[2..], 16)
                .ok()
                .and_then(char::from_u32)
                .ok_or_else(|| error(line, &format!("`&{e};` is not a character")))?,
            e if e.starts_with('#') => e[1..]
                .parse::<u32>()
                .ok()
                .and_then(char::from_u32)
                .ok_or_else(|| error(line, &format!("`&{e};` is not a character")))?,
            e => return Err(error(line, &format!("unknown entity `&{e};`"))),
        };
        out.push(c);
        rest = &after[end + 1..];
    }
    out.push_str(rest);
    Ok(out)
}

/// Parse a tag's inside (`name a="1" b='2'`) into its local name and attributes.
fn tag(inner: &str, line: usize) -> Result<(String, Vec<(String, String)>), TrackError> {
    let inner = inner.trim();
    let name_end = inner
        .find(|c: char| c.is_whitespace())
        .unwrap_or(inner.len());
    let name = &inner[..name_end];
    if name.is_empty() {
        return Err(error(line, "a tag with no name"));
    }
    let mut attrs = Vec::new();
    let mut rest = inner[name_end..].trim_start();
    while !rest.is_empty() {
        let Some(eq) = rest.find('=') else {
            return Err(error(line, &format!("attribute `{rest}` has no value")));
        };
        let key = rest[..eq].trim();
        let after = rest[eq + 1..].trim_start();
        let Some(q) = after.chars().next().filter(|c| *c == '"' || *c == '\'') else {
            return Err(error(
                line,
                &format!("attribute `{key}`: its value needs quotes"),
            ));
        };
        let Some(close) = after[1..].find(q) else {
            return Err(error(
                line,
                &format!("attribute `{key}`: its value's quote is not closed"),
            ));
        };
        attrs.push((local(key).to_string(), decode(&after[1..1 + close], line)?));
        rest = after[close + 2..].trim_start();
    }
    Ok((local(name).to_string(), attrs))
}

/// Read a document into events, checking that tags nest.
pub(crate) fn events(text: &str) -> Result<Vec<Event>, TrackError> {
    let mut out = Vec::new();
    let mut open: Vec<(String, usize)> = Vec::new();
    let mut line = 1usize;
    let mut rest = text;
    let lines_in = |s: &str| s.bytes().filter(|&b| b == b'\n').count();
    while !rest.is_empty() {
        let Some(lt) = rest.find('<') else {
            if !rest.trim().is_empty() && !open.is_empty() {
                out.push(Event::Text(decode(rest, line)?));
            }
            break;
        };
        if lt > 0 {
            let t = &rest[..lt];
            if !open.is_empty() && !t.trim().is_empty() {
                out.push(Event::Text(decode(t, line)?));
            }
            line += lines_in(t);
        }
        rest = &rest[lt..];
        let skip_to = |end: &str, what: &str| -> Result<usize, TrackError> {
            rest.find(end)
                .map(|i| i + end.len())
                .ok_or_else(|| error(line, &format!("{what} is not closed")))
        };
        let used = if rest.starts_with("<!--") {
            skip_to("-->", "a comment")?
        } else if rest.starts_with("<![CDATA[") {
            let n = skip_to("]]>", "a CDATA section")?;
            if !open.is_empty() {
                out.push(Event::Text(rest[9..n - 3].to_string()));
            }
            n
        } else if rest.starts_with("<?") {
            skip_to("?>", "a processing instruction")?
        } else if rest.starts_with("<!") {
            skip_to(">", "a declaration")?
        } else {
            let n = skip_to(">", "a tag")?;
            let inner = &rest[1..n - 1];
            if let Some(name) = inner.strip_prefix('/') {
                let name = local(name.trim()).to_string();
                match open.pop() {
                    Some((o, _)) if o == name => {}
                    Some((o, at)) => {
                        return Err(error(
                            line,
                            &format!("`</{name}>` closes `<{o}>` opened on line {at}"),
                        ))
                    }
                    None => return Err(error(line, &format!("`</{name}>` closes nothing"))),
                }
                out.push(Event::End { name });
            } else {
                let (self_closing, inner) = match inner.strip_suffix('/') {
                    Some(i) => (true, i),
                    None => (false, inner),
                };
                let (name, attrs) = tag(inner, line)?;
                out.push(Event::Start {
                    name: name.clone(),
                    attrs,
                    line,
                });
                if self_closing {
                    out.push(Event::End { name });
                } else {
                    open.push((name, line));
                }
            }
            n
        };
        line += lines_in(&rest[..used]);
        rest = &rest[used..];
    }
    if let Some((o, at)) = open.pop() {
        return Err(error(
            line,
            &format!("the file ends inside `<{o}>` opened on line {at} (a truncated file?)"),
        ));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tags_attributes_text_and_lines() {
        let e = events("<?xml version=\"1.0\"?>\n<!-- hi -->\n<gpx:a x='1' y=\"&lt;2\">t&amp;u<b/>\n<![CDATA[c]]></gpx:a>").unwrap();
        assert_eq!(
            e[0],
            Event::Start {
                name: "a".into(),
                attrs: vec![("x".into(), "1".into()), ("y".into(), "<2".into())],
                line: 3
            }
        );
        assert_eq!(e[1], Event::Text("t&u".into()));
        assert_eq!(e[3], Event::End { name: "b".into() });
        assert_eq!(e[4], Event::Text("c".into()));
        assert!(events("<a><b></a>").is_err());
        let t = events("<a>\n<b>").unwrap_err().to_string();
        assert!(t.contains("line 2") && t.contains("`<b>`"), "{t}");
    }
}
