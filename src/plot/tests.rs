//! The SVG writer's tests: layout, ticks, ranges, what is dropped, byte
//! stability.

use super::*;
use crate::numfmt::{fixed, tenths as num};

/// Minimal well-formedness check: balanced, properly nested tags, quoted
/// attributes, valid entity references, no stray `<` or `&` in text.
fn check_well_formed(doc: &str) -> Result<(), String> {
    let b = doc.as_bytes();
    let mut stack: Vec<&str> = Vec::new();
    let mut i = 0;
    let mut roots = 0;
    let check_entities = |text: &str| -> Result<(), String> {
        let mut rest = text;
        while let Some(p) = rest.find('&') {
            let tail = &rest[p + 1..];
            let end = tail.find(';').ok_or("unterminated entity")?;
            let name = &tail[..end];
            let ok = matches!(name, "amp" | "lt" | "gt" | "quot" | "apos")
                || (name.starts_with('#') && name[1..].chars().all(|c| c.is_ascii_digit()));
            if !ok {
                return Err(format!("bad entity &{name};"));
            }
            rest = &tail[end + 1..];
        }
        Ok(())
    };
    while i < b.len() {
        if b[i] == b'<' {
            let end = doc[i..].find('>').ok_or("unterminated tag")? + i;
            let tag = &doc[i + 1..end];
            if let Some(name) = tag.strip_prefix('/') {
                let open = stack.pop().ok_or(format!("unmatched </{name}>"))?;
                if open != name.trim() {
                    return Err(format!("<{open}> closed by </{name}>"));
                }
            } else {
                let self_closing = tag.ends_with('/');
                let body = tag.trim_end_matches('/');
                let name_end = body.find(char::is_whitespace).unwrap_or(body.len());
                let name = &body[..name_end];
                if name.is_empty() || !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '-') {
                    return Err(format!("bad tag name {name:?}"));
                }
                // Attributes: name="value" pairs.
                let mut attrs = body[name_end..].trim();
                while !attrs.is_empty() {
                    let eq = attrs
                        .find("=\"")
                        .ok_or(format!("bad attribute in <{tag}>"))?;
                    let an = &attrs[..eq];
                    if an.is_empty() || an.contains(|c: char| c.is_whitespace() || c == '"') {
                        return Err(format!("bad attribute name {an:?}"));
                    }
                    let val_end = attrs[eq + 2..].find('"').ok_or("unterminated value")? + eq + 2;
                    let val = &attrs[eq + 2..val_end];
                    if val.contains('<') {
                        return Err("< in attribute".into());
                    }
                    check_entities(val)?;
                    attrs = attrs[val_end + 1..].trim_start();
                }
                if stack.is_empty() {
                    roots += 1;
                }
                if !self_closing {
                    stack.push(name);
                }
            }
            i = end + 1;
        } else {
            let end = doc[i..].find('<').map_or(b.len(), |p| p + i);
            let text = &doc[i..end];
            if stack.is_empty() && !text.trim().is_empty() {
                return Err("text outside root".into());
            }
            if text.contains('>') {
                // Allowed by XML, but we always escape it.
                return Err("unescaped > in text".into());
            }
            check_entities(text)?;
            i = end;
        }
    }
    if !stack.is_empty() {
        return Err(format!("unclosed {stack:?}"));
    }
    if roots != 1 {
        return Err(format!("{roots} root elements"));
    }
    Ok(())
}

fn sample_figure() -> Figure {
    let n = 2000;
    let trace: Vec<(f64, f64)> = (0..n)
        .map(|i| {
            let t = i as f64 * 0.02;
            (t, (t).sin() + 0.3 * (3.1 * t).cos())
        })
        .collect();
    let phase: Vec<(f64, f64)> = (0..n)
        .map(|i| {
            let t = i as f64 * 0.02;
            ((t).sin() * (-0.02 * t).exp(), (t).cos() * (-0.02 * t).exp())
        })
        .collect();
    let scatter: Vec<(f64, f64)> = (0..50_000)
        .map(|i| {
            let w = 0.5 + 1.5 * (i % 500) as f64 / 500.0;
            let j = (i / 500) as f64;
            (w, (w * 7.0 + j * 0.37).sin() * w)
        })
        .collect();
    let spectrum: Vec<(f64, f64)> = (0..1024)
        .map(|i| {
            let f = i as f64 / 1024.0 * 5.0;
            let peak = |c: f64, a: f64| a / (1.0 + ((f - c) / 0.02).powi(2));
            (
                f,
                1e-6 + peak(1.0, 1.0) + peak(2.0, 0.05) + peak(3.0, 0.002),
            )
        })
        .collect();
    Figure {
        title: "Worm + helical pair: ζ = 0.05, β_b = 1 <test> & more".into(),
        columns: 2,
        panels: vec![
            Panel {
                series: vec![
                    Series::line("x(τ)", trace.clone()),
                    Series::line(
                        "x′(τ)",
                        trace.iter().map(|&(t, x)| (t, 0.5 * x + 0.2)).collect(),
                    )
                    .with_style(Style::Line { width: 1.0 }),
                ],
                markers_x: vec![(10.0, "transient end".into())],
                ..Panel::new("Time trace", "τ", "x")
            },
            Panel {
                series: vec![Series::line("", phase)],
                ..Panel::new("Phase plane", "x", "x′")
            },
            Panel {
                series: vec![Series::scatter("", scatter)],
                ..Panel::new("Bifurcation (50 000 points)", "ω", "x at τ = 2πk/ω")
            },
            Panel {
                series: vec![Series::line("|X(f)|", spectrum)],
                log_y: true,
                markers_x: vec![(1.0, "ω".into()), (2.0, "2ω".into()), (3.0, "3ω".into())],
                ..Panel::new("Spectrum", "f / f_mesh", "amplitude")
            },
        ],
        panel_width: 480.0,
        panel_height: 320.0,
    }
}

fn assert_ticks(got: Vec<f64>, want: &[f64]) {
    assert_eq!(got.len(), want.len(), "{got:?} vs {want:?}");
    for (g, w) in got.iter().zip(want) {
        assert!(
            (g - w).abs() <= 1e-12 * w.abs().max(1.0),
            "{got:?} vs {want:?}"
        );
    }
}

#[test]
fn nice_ticks_unit_range() {
    let t = nice_ticks(0.0, 1.0, 5);
    assert_eq!(t, vec![0.0, 0.2, 0.4, 0.6, 0.8, 1.0]); // exact doubles
}

#[test]
fn nice_ticks_small_range() {
    assert_ticks(nice_ticks(0.0013, 0.0071, 5), &[0.002, 0.004, 0.006]);
    assert_ticks(
        nice_ticks(0.0013, 0.0071, 10),
        &[0.002, 0.003, 0.004, 0.005, 0.006, 0.007],
    );
    assert_ticks(
        nice_ticks(0.0013, 0.0071, 12),
        &[
            0.0015, 0.002, 0.0025, 0.003, 0.0035, 0.004, 0.0045, 0.005, 0.0055, 0.006, 0.0065,
            0.007,
        ],
    );
}

#[test]
fn nice_ticks_negative_and_reversed() {
    assert_ticks(nice_ticks(-37.0, -2.0, 4), &[-30.0, -20.0, -10.0]);
    assert_ticks(nice_ticks(-1.0, 1.0, 4), &[-1.0, -0.5, 0.0, 0.5, 1.0]);
    assert_ticks(nice_ticks(1.0, -1.0, 4), &[-1.0, -0.5, 0.0, 0.5, 1.0]);
    // No -0.0 sneaks in.
    assert!(nice_ticks(-1.0, 1.0, 4)[2].is_sign_positive());
}

#[test]
fn nice_ticks_degenerate() {
    assert_eq!(nice_ticks(3.5, 3.5, 5), vec![3.5]);
    assert!(nice_ticks(f64::NAN, 1.0, 5).is_empty());
    assert!(nice_ticks(0.0, f64::INFINITY, 5).is_empty());
    assert_ticks(nice_ticks(0.0, 1.0, 0), &[0.0, 1.0]);
    // Padded constant range gives ticks around the value.
    let (lo, hi) = pad_range(5.0, 5.0);
    assert_eq!((lo, hi), (4.5, 5.5));
    assert!(nice_ticks(lo, hi, 5).contains(&5.0));
    assert_eq!(pad_range(0.0, 0.0), (-1.0, 1.0));
}

#[test]
fn tick_labels() {
    assert_eq!(linear_labels(&[0.0, 0.2, 1.0], -1), ["0.0", "0.2", "1.0"]);
    assert_eq!(linear_labels(&[-10.0, 0.0, 10.0], 1), ["-10", "0", "10"]);
    assert_eq!(linear_labels(&[1e-6, 2e-6], -6), ["1e-6", "2e-6"]);
    assert_eq!(linear_labels(&[0.0, 1.5e-6], -7), ["0", "1.5e-6"]);
    assert_eq!(linear_labels(&[2e7, 4e7], 7), ["2e7", "4e7"]);
    assert_eq!(fixed(-0.0001, 2), "0.00");
}

#[test]
fn log_tick_decades() {
    assert_eq!(log_ticks(-3, 1, 10), vec![-3, -2, -1, 0, 1]);
    assert_eq!(log_ticks(1, -3, 10), vec![-3, -2, -1, 0, 1]);
    assert_eq!(log_ticks(-12, 0, 5), vec![-12, -9, -6, -3, 0]);
    assert_eq!(log_ticks(2, 2, 5), vec![2]);
}

#[test]
fn log_panel_drops_non_positive_and_labels_powers() {
    let fig = Figure {
        panels: vec![Panel {
            series: vec![Series::line(
                "",
                vec![
                    (0.0, 0.001),
                    (1.0, -5.0),
                    (2.0, 0.0),
                    (3.0, 0.02),
                    (4.0, 3.0),
                ],
            )],
            log_y: true,
            ..Panel::new("spec", "f", "A")
        }],
        ..Figure::default()
    };
    let svg = fig.to_svg();
    check_well_formed(&svg).unwrap();
    for k in -3..=1 {
        assert!(svg.contains(&format!(">{k}</tspan>")), "missing 10^{k}");
    }
    assert!(!svg.contains(">-4</tspan>") && !svg.contains(">2</tspan>"));
    // The line is broken at the two dropped points: two subpaths.
    let d = series_paths(&svg);
    assert_eq!(d.len(), 1);
    assert_eq!(d[0].matches('M').count(), 2, "{}", d[0]);
}

fn series_paths(svg: &str) -> Vec<String> {
    svg.lines()
        .filter(|l| l.starts_with("<path class=\"series\""))
        .map(|l| {
            let a = l.find(" d=\"").unwrap() + 4;
            let b = l[a..].find('"').unwrap() + a;
            l[a..b].to_string()
        })
        .collect()
}

#[test]
fn xml_escaping() {
    assert_eq!(
        escape_xml("a<b & c>\"d\"'"),
        "a&lt;b &amp; c&gt;&quot;d&quot;&apos;"
    );
    assert_eq!(escape_xml("ζ β_b\u{1}x"), "ζ β_bx");
    let fig = Figure {
        title: "<script>&".into(),
        panels: vec![Panel {
            series: vec![
                Series::line("a<1", vec![(0.0, 0.0), (1.0, 1.0)]),
                Series::line("b&2", vec![(0.0, 1.0), (1.0, 0.0)]),
            ],
            markers_x: vec![(0.5, "\"m\"".into())],
            ..Panel::new("ζ < 0.1 & β_b", "x<", "y&")
        }],
        ..Figure::default()
    };
    let svg = fig.to_svg();
    check_well_formed(&svg).unwrap();
    assert!(svg.contains("&lt;script&gt;&amp;"));
    assert!(svg.contains("ζ &lt; 0.1 &amp; β_b"));
    assert!(svg.contains("a&lt;1") && svg.contains("b&amp;2"));
    assert!(!svg.contains("<script"));
}

#[test]
fn nan_and_infinite_points_are_skipped() {
    let pts = vec![
        (0.0, 0.0),
        (1.0, f64::NAN),
        (2.0, 2.0),
        (f64::INFINITY, 3.0),
        (3.0, 3.0),
        (4.0, f64::NEG_INFINITY),
    ];
    let fig = Figure {
        panels: vec![Panel {
            series: vec![Series::line("", pts.clone()), Series::scatter("", pts)],
            ..Panel::default()
        }],
        ..Figure::default()
    };
    let svg = fig.to_svg();
    check_well_formed(&svg).unwrap();
    assert!(!svg.contains("NaN") && !svg.contains("inf"));
    let d = series_paths(&svg);
    assert_eq!(d.len(), 2);
    assert_eq!(
        d[0].matches('M').count(),
        3,
        "line broken at gaps: {}",
        d[0]
    );
    assert_eq!(
        d[1].matches(['M', 'm']).count(),
        3,
        "three finite dots: {}",
        d[1]
    );
    // Range comes from finite points only: x ticks up to 3.
    assert!(svg.contains(">3.0</text>") || svg.contains(">3</text>"));
}

#[test]
fn empty_panels_and_series() {
    let fig = Figure {
        panels: vec![
            Panel::new("empty", "x", "y"),
            Panel {
                series: vec![
                    Series::line("a", vec![]),
                    Series::line("b", vec![(f64::NAN, 1.0)]),
                ],
                ..Panel::new("no finite", "x", "y")
            },
            Panel {
                series: vec![Series::line("neg", vec![(0.0, -1.0)])],
                log_y: true,
                ..Panel::default()
            },
        ],
        columns: 3,
        ..Figure::default()
    };
    let svg = fig.to_svg();
    check_well_formed(&svg).unwrap();
    assert_eq!(svg.matches(">no data</text>").count(), 3);
    assert_eq!(svg.matches("class=\"frame\"").count(), 3);
    assert!(series_paths(&svg).is_empty());
    // Empty figure is still a valid document.
    check_well_formed(&Figure::default().to_svg()).unwrap();
}

#[test]
fn constant_series_gets_padded_range() {
    let fig = Figure {
        panels: vec![Panel {
            series: vec![Series::line("", vec![(1.0, 7.0), (1.0, 7.0)])],
            ..Panel::default()
        }],
        ..Figure::default()
    };
    let svg = fig.to_svg();
    check_well_formed(&svg).unwrap();
    assert!(!svg.contains("NaN"));
    assert!(svg.contains(">7.0</text>"), "{svg}");
    assert!(svg.contains(">1.00</text>") || svg.contains(">1.0</text>"));
}

#[test]
fn four_panels_four_frames_and_well_formed() {
    let svg = sample_figure().to_svg();
    check_well_formed(&svg).unwrap();
    assert_eq!(svg.matches("<rect class=\"frame\"").count(), 4);
    assert_eq!(svg.matches("<g class=\"panel\"").count(), 4);
    // 2 × 2 grid of 480 × 320 cells plus the title strip.
    assert!(
        svg.starts_with("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"960\" height=\"670\"")
    );
    // Legend only in the panel with two named series.
    assert_eq!(svg.matches("class=\"legend\"").count(), 1);
    // 50 000 scatter points and 5 000 line points stay compact.
    assert!(svg.len() < 1_000_000, "{} bytes", svg.len());
}

#[test]
fn deterministic_bytes() {
    let a = sample_figure().to_svg();
    let b = sample_figure().to_svg();
    assert_eq!(a, b);
    assert_eq!(a, sample_figure().clone().to_svg());
}

#[test]
fn fixed_ranges_clip_and_markers_outside_skipped() {
    let fig = Figure {
        panels: vec![Panel {
            series: vec![Series::line(
                "",
                vec![(-1e300, 0.0), (0.5, 0.5), (1e300, 1.0)],
            )],
            x_range: Some((1.0, 0.0)), // reversed: swapped
            y_range: Some((0.0, 1.0)),
            markers_x: vec![(2.0, "outside".into()), (0.25, "inside".into())],
            ..Panel::default()
        }],
        ..Figure::default()
    };
    let svg = fig.to_svg();
    check_well_formed(&svg).unwrap();
    assert!(svg.contains(">inside</text>") && !svg.contains("outside"));
    assert!(svg.contains("clip-path=\"url(#gs-clip-0)\""));
    assert_eq!(svg.matches("class=\"marker\"").count(), 1);
}

/// Decodes the `M/m/l/h/v` paths we write into absolute subpaths (px).
fn decode_path(d: &str) -> Vec<Vec<(f64, f64)>> {
    let mut out: Vec<Vec<(f64, f64)>> = Vec::new();
    let (mut x, mut y) = (0.0, 0.0);
    let mut cmd = ' ';
    let mut nums: Vec<f64> = Vec::new();
    let mut flush = |cmd: char, nums: &mut Vec<f64>, x: &mut f64, y: &mut f64| {
        match cmd {
            'M' | 'm' => {
                if cmd == 'M' {
                    (*x, *y) = (nums[0], nums[1]);
                } else {
                    (*x, *y) = (*x + nums[0], *y + nums[1]);
                }
                out.push(vec![(*x, *y)]);
                assert_eq!(nums.len(), 2);
            }
            'l' => {
                for c in nums.chunks(2) {
                    (*x, *y) = (*x + c[0], *y + c[1]);
                    out.last_mut().unwrap().push((*x, *y));
                }
            }
            'h' => {
                *x += nums[0];
                out.last_mut().unwrap().push((*x, *y));
            }
            'v' => {
                *y += nums[0];
                out.last_mut().unwrap().push((*x, *y));
            }
            ' ' => {}
            c => panic!("unexpected command {c}"),
        }
        nums.clear();
    };
    let mut tok = String::new();
    for c in d.chars().chain(std::iter::once('E')) {
        if c.is_ascii_digit() || c == '.' || (c == '-' && tok.is_empty()) {
            tok.push(c);
            continue;
        }
        if !tok.is_empty() {
            nums.push(tok.parse().unwrap());
            tok.clear();
        }
        if c == '-' {
            tok.push(c);
        } else if c.is_ascii_alphabetic() {
            flush(cmd, &mut nums, &mut x, &mut y);
            cmd = c;
        }
    }
    out
}

fn frame_rect(svg: &str) -> (f64, f64, f64, f64) {
    let l = svg
        .lines()
        .find(|l| l.starts_with("<rect class=\"frame\""))
        .unwrap();
    let attr = |name: &str| -> f64 {
        let a = l.find(&format!(" {name}=\"")).unwrap() + name.len() + 3;
        let b = l[a..].find('"').unwrap() + a;
        l[a..b].parse().unwrap()
    };
    (attr("x"), attr("y"), attr("width"), attr("height"))
}

#[test]
fn relative_paths_decode_to_exact_positions() {
    let pts = vec![(0.0, 0.0), (0.5, 1.0), (1.0, 0.0), (0.25, 0.75)];
    for style in [
        Style::Line { width: 1.0 },
        Style::Scatter { radius: 1.0 },
        Style::Steps { width: 1.0 },
    ] {
        let fig = Figure {
            panels: vec![Panel {
                series: vec![Series::line("", pts.clone()).with_style(style)],
                x_range: Some((0.0, 1.0)),
                y_range: Some((0.0, 1.0)),
                ..Panel::new("t", "x", "y")
            }],
            ..Figure::default()
        };
        let svg = fig.to_svg();
        check_well_formed(&svg).unwrap();
        let (fx, fy, fw, fh) = frame_rect(&svg);
        let expect: Vec<(f64, f64)> = pts
            .iter()
            .map(|&(x, y)| (fx + x * fw, fy + fh - y * fh))
            .collect();
        let got: Vec<(f64, f64)> = decode_path(&series_paths(&svg)[0]).concat();
        let got: Vec<(f64, f64)> = match style {
            // Steps insert the corner points; keep every other vertex.
            Style::Steps { .. } => {
                assert_eq!(got.len(), 2 * pts.len() - 1, "{got:?}");
                got.iter().step_by(2).copied().collect()
            }
            // Each dot is a move plus a zero-length `h0`.
            Style::Scatter { .. } => {
                assert_eq!(got.len(), 2 * pts.len(), "{got:?}");
                got.iter().step_by(2).copied().collect()
            }
            Style::Line { .. } => got,
        };
        assert_eq!(got.len(), expect.len(), "{style:?}: {got:?}");
        for (g, e) in got.iter().zip(&expect) {
            assert!(
                (g.0 - e.0).abs() < 0.051 && (g.1 - e.1).abs() < 0.051,
                "{style:?}: {got:?} vs {expect:?}"
            );
        }
    }
}

#[test]
fn scatter_dedups_identical_pixels() {
    let pts: Vec<(f64, f64)> = (0..10_000)
        .map(|i| ((i % 3) as f64, (i % 2) as f64))
        .collect();
    let fig = Figure {
        panels: vec![Panel {
            series: vec![Series::scatter("", pts)],
            ..Panel::default()
        }],
        ..Figure::default()
    };
    let d = series_paths(&fig.to_svg());
    assert_eq!(d[0].matches(['M', 'm']).count(), 6);
}

#[test]
fn number_formatting() {
    assert_eq!(num(12.34), "12.3");
    assert_eq!(num(12.0), "12");
    assert_eq!(num(-0.04), "0");
    assert_eq!(num(-0.46), "-0.5");
    assert_eq!(Color(0, 0x72, 0xB2).hex(), "#0072b2");
}

#[test]
#[ignore = "writes /tmp/edge.svg for a visual check"]
fn write_edge_cases() {
    let tiny: Vec<(f64, f64)> = (0..200)
        .map(|i| (i as f64 * 1e-4, 1e-7 * (i as f64 * 0.1).sin()))
        .collect();
    let big: Vec<(f64, f64)> = (0..200)
        .map(|i| (-(i as f64), 1e7 + 3e6 * (i as f64 * 0.05).cos()))
        .collect();
    let steps: Vec<(f64, f64)> = (0..12).map(|i| (i as f64, ((i * 7) % 5) as f64)).collect();
    let wide_log: Vec<(f64, f64)> = (1..400)
        .map(|i| (i as f64, 10f64.powf(-(i as f64) / 20.0)))
        .collect();
    let fig = Figure {
        title: String::new(),
        columns: 3,
        panels: vec![
            Panel {
                series: vec![Series::line("tiny", tiny)],
                ..Panel::new("1e-7 amplitude", "t [s]", "x [m]")
            },
            Panel {
                series: vec![Series::line("", big)],
                ..Panel::new("large, negative x", "", "")
            },
            Panel {
                series: vec![
                    Series::line("steps", steps.clone()).with_style(Style::Steps { width: 2.0 }),
                    Series::scatter("pts", steps).with_style(Style::Scatter { radius: 3.0 }),
                    Series::line("const", vec![(0.0, 2.5), (11.0, 2.5)]),
                ],
                ..Panel::new("steps + legend", "k", "n")
            },
            Panel {
                series: vec![Series::line("", vec![(0.0, 7.0), (1.0, 7.0)])],
                ..Panel::new("constant", "x", "y")
            },
            Panel::new("empty", "x", "y"),
            Panel {
                series: vec![Series::line("", wide_log)],
                log_y: true,
                ..Panel::new("20 decades", "i", "A")
            },
        ],
        panel_width: 300.0,
        panel_height: 220.0,
    };
    std::fs::write("/tmp/edge.svg", fig.to_svg()).unwrap();
}

#[test]
#[ignore = "writes /tmp/sample.svg for a visual check"]
fn write_sample() {
    std::fs::write("/tmp/sample.svg", sample_figure().to_svg()).unwrap();
}
