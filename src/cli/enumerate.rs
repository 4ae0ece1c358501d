//! `carcase enumerate N`: the combinatorial triangulations of thesis Part I, listed in
//! plantri's planar code or as face lists, or counted.

use std::io::{self, BufWriter, Write};
use std::path::PathBuf;

use anyhow::{bail, Context, Result};
use carcase::enumerate::{
    count, count_by_degree3, enumerate, enumerate_animals, enumerate_polygons, write_faces,
    write_planar_code, write_planar_code_header, Class, Part, Polygon, MAXN,
};
use clap::{Args, ValueEnum};

/// The class names on the command line.
#[derive(Clone, Copy, ValueEnum)]
pub enum ClassArg {
    /// Every triangulation of the sphere (simple, 3-connected), as plantri lists them.
    All,
    /// Dissectible (stacked) triangulations, thesis Table 4.3.
    Stacked,
    /// Triangulations without vertices of degree 3, thesis Table 4.9.
    Mindeg4,
    /// Dissectible polygons: triangulated convex N-gons up to symmetry, thesis Table 5.1.
    Polygons,
    /// Tree-like triangular animals, thesis Table 6.1.
    Animals,
}

impl From<ClassArg> for Class {
    fn from(c: ClassArg) -> Self {
        match c {
            ClassArg::All => Class::All,
            ClassArg::Stacked => Class::Stacked,
            ClassArg::Mindeg4 => Class::MinDeg4,
            ClassArg::Polygons => Class::Polygons,
            ClassArg::Animals => Class::Animals,
        }
    }
}

/// Output formats of the listing.
#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ListFormat {
    /// plantri's binary planar code (sphere classes only), for piping into plantri's tools.
    Planar,
    /// Text: "N F", then one 0-based counter-clockwise face "a b c" per line, then a blank
    /// line, per member.
    Faces,
}

/// Lists (or counts) every member of a class of triangulations with N vertices, each once
/// up to isomorphism (mirror images identified).
#[derive(Args)]
pub struct EnumerateArgs {
    /// Number of vertices (4 or more; 3 or more for polygons and animals).
    pub n: usize,
    /// Which class to enumerate.
    #[arg(long, value_enum, default_value = "all")]
    pub class: ClassArg,
    /// Print only the number of members (in parallel, nothing listed).
    #[arg(long, conflicts_with_all = ["output", "format"])]
    pub count: bool,
    /// Print the split by number of degree-3 vertices (thesis Table 4.3; stacked only).
    #[arg(long, conflicts_with_all = ["output", "format", "count"])]
    pub by_v3: bool,
    /// Listing format [default: planar for sphere classes, faces for polygons and animals].
    #[arg(long, value_enum)]
    pub format: Option<ListFormat>,
    /// Write the listing to this file (atomically) instead of standard output.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Only part I of M disjoint parts (0 <= I < M), like plantri's res/mod: the parts of
    /// one M together list every member exactly once.
    #[arg(long, value_parser = parse_part, default_value = "0/1")]
    pub part: Part,
}

/// Parses `I/M` into a [`Part`].
fn parse_part(s: &str) -> Result<Part, String> {
    let (i, m) = s
        .split_once('/')
        .ok_or_else(|| format!("expected I/M (e.g. 0/4), not {s:?}"))?;
    let i: u32 = i
        .trim()
        .parse()
        .map_err(|_| format!("part index {i:?} is not a number"))?;
    let m: u32 = m
        .trim()
        .parse()
        .map_err(|_| format!("number of parts {m:?} is not a number"))?;
    Part::new(i, m).ok_or_else(|| format!("part {i}/{m}: need 0 <= I < M"))
}

/// Whether the class consists of sphere triangulations.
fn is_sphere(class: Class) -> bool {
    matches!(class, Class::All | Class::Stacked | Class::MinDeg4)
}

/// Runs `enumerate`.
pub fn run(args: &EnumerateArgs) -> Result<()> {
    let class = Class::from(args.class);
    let min = if is_sphere(class) { 4 } else { 3 };
    if !(min..=MAXN).contains(&args.n) {
        bail!(
            "N = {} is out of range: class {} needs {min} to {MAXN} vertices",
            args.n,
            class_name(args.class)
        );
    }
    if args.by_v3 {
        if class != Class::Stacked {
            bail!("--by-v3 is the split of stacked triangulations; use it with --class stacked");
        }
        if args.part != Part::WHOLE {
            bail!("--by-v3 counts the whole class; it does not take --part");
        }
        let split = count_by_degree3(args.n);
        let first = split.iter().position(|&c| c > 0).unwrap_or(0);
        println!("v3 count");
        for (k, c) in split.iter().enumerate().skip(first) {
            println!("{k} {c}");
        }
        println!("total {}", split.iter().sum::<u64>());
        return Ok(());
    }
    if args.count {
        let c = count(class, args.n, args.part).with_context(|| {
            format!(
                "counting {} with {} vertices",
                class_name(args.class),
                args.n
            )
        })?;
        println!("{c}");
        return Ok(());
    }
    let format = args.format.unwrap_or(if is_sphere(class) {
        ListFormat::Planar
    } else {
        ListFormat::Faces
    });
    if format == ListFormat::Planar && !is_sphere(class) {
        bail!(
            "planar code is for sphere triangulations; list {} with --format faces",
            class_name(args.class)
        );
    }
    match &args.output {
        Some(path) => {
            let listed = carcase::io::write_atomically(
                path,
                |w| list(args, class, format, w),
                anyhow::Error::from,
            )
            .with_context(|| format!("writing {}", path.display()))?;
            println!("wrote {} ({listed} members)", path.display());
        }
        None => {
            let stdout = io::stdout();
            let mut w = BufWriter::with_capacity(1 << 16, stdout.lock());
            match list(args, class, format, &mut w).and_then(|_| w.flush().map_err(Into::into)) {
                Ok(()) => {}
                // A closed pipe (`| head`) is the reader's choice, not an error.
                Err(e) if is_broken_pipe(&e) => {}
                Err(e) => return Err(e.context("writing to standard output")),
            }
        }
    }
    Ok(())
}

/// The class name as typed on the command line.
fn class_name(c: ClassArg) -> &'static str {
    match c {
        ClassArg::All => "all",
        ClassArg::Stacked => "stacked",
        ClassArg::Mindeg4 => "mindeg4",
        ClassArg::Polygons => "polygons",
        ClassArg::Animals => "animals",
    }
}

fn is_broken_pipe(e: &anyhow::Error) -> bool {
    e.chain().any(|c| {
        c.downcast_ref::<io::Error>()
            .is_some_and(|e| e.kind() == io::ErrorKind::BrokenPipe)
    })
}

/// Streams the listing to `w`; returns how many members were written.
fn list<W: Write>(
    args: &EnumerateArgs,
    class: Class,
    format: ListFormat,
    w: &mut W,
) -> Result<u64> {
    let mut written = 0u64;
    let mut failure: Option<io::Error> = None;
    // Writes one member unless an earlier write failed (the generators cannot be stopped).
    let mut put = |write: &mut dyn FnMut() -> io::Result<()>| {
        if failure.is_none() {
            match write() {
                Ok(()) => written += 1,
                Err(e) => failure = Some(e),
            }
        }
    };
    match class {
        Class::Polygons => enumerate_polygons(args.n, args.part, &mut |p| {
            put(&mut || write_polygon(w, p));
        }),
        Class::Animals => enumerate_animals(args.n, args.part, &mut |a| {
            put(&mut || write_polygon(w, &a.polygon));
        }),
        _ => {
            if format == ListFormat::Planar {
                write_planar_code_header(w)?;
            }
            enumerate(class, args.n, args.part, &mut |t| {
                put(&mut || match format {
                    ListFormat::Planar => write_planar_code(w, t),
                    ListFormat::Faces => write_faces(w, t),
                });
            })
            .with_context(|| {
                format!(
                    "enumerating {} with {} vertices",
                    class_name(args.class),
                    args.n
                )
            })?;
        }
    }
    match failure {
        Some(e) => Err(e.into()),
        None => Ok(written),
    }
}

/// Writes a triangulated polygon in the face-list format.
fn write_polygon(w: &mut dyn Write, p: &Polygon) -> io::Result<()> {
    let faces = p.triangles();
    writeln!(w, "{} {}", p.n(), faces.len())?;
    for [a, b, c] in faces {
        writeln!(w, "{a} {b} {c}")?;
    }
    writeln!(w)
}
