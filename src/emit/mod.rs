//! The last stage — emit: one module per output format.

pub mod advice;
pub mod body;
pub mod build;
pub mod cadquery;
pub mod fea_table;
pub mod glb;
pub mod html;
pub mod mjcf;
pub mod mold;
pub mod outputs;
pub mod report;
pub mod scad;
pub mod script;
pub mod sensitivity;
pub mod smooth;
pub mod stl;
pub mod summary;
pub mod table;

use std::io::Write;
use std::path::Path;

/// Write several files atomically, like [`write_atomic`] each, but syncing them to disk
/// together (a thread per file, so the file system can commit them in one go): every
/// temporary file is written and synced before any is renamed into place. On an error nothing
/// more is renamed and the temporary files are removed; files renamed before it stay.
pub fn write_atomic_all(files: &[(std::path::PathBuf, Vec<u8>)]) -> Result<(), (std::path::PathBuf, std::io::Error)> {
    let tmp: Vec<std::path::PathBuf> = files.iter().map(|(path, _)| temporary(path)).collect();
    // At most 16 writers at a time.
    let mut written: Vec<std::io::Result<()>> = Vec::with_capacity(files.len());
    for (chunk, tmp_chunk) in files.chunks(16).zip(tmp.chunks(16)) {
        std::thread::scope(|scope| {
            let handles: Vec<_> = chunk
                .iter()
                .zip(tmp_chunk)
                .map(|((_, bytes), t)| {
                    scope.spawn(move || {
                        let mut f = std::fs::File::create(t)?;
                        f.write_all(bytes)?;
                        f.sync_all()
                    })
                })
                .collect();
            written.extend(
                handles.into_iter().map(|h| h.join().unwrap_or_else(|_| Err(std::io::Error::other("writer panicked")))),
            );
        });
    }
    let cleanup = |from: usize| {
        for t in &tmp[from..] {
            let _ = std::fs::remove_file(t);
        }
    };
    for (i, result) in written.into_iter().enumerate() {
        if let Err(e) = result {
            cleanup(0);
            return Err((files[i].0.clone(), e));
        }
    }
    for (i, ((path, _), t)) in files.iter().zip(&tmp).enumerate() {
        if let Err(e) = std::fs::rename(t, path) {
            cleanup(i);
            return Err((path.clone(), e));
        }
    }
    Ok(())
}

/// The temporary file [`write_atomic`] writes before renaming it to `path`.
fn temporary(path: &Path) -> std::path::PathBuf {
    let dir = path.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    dir.join(format!(".{name}.tmp{}", std::process::id()))
}

/// Write `bytes` to `path` atomically: a temporary file in the same folder, then a rename,
/// so a failed run never leaves a half-written file behind.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let dir = path.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let tmp = dir.join(format!(".{name}.tmp{}", std::process::id()));
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}
