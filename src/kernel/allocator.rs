//! Handing freed memory back to the operating system.
//!
//! glibc keeps memory a program frees for its next allocations, and after a large block is
//! freed it serves blocks up to that size from its heap, whose free pages it returns only
//! when asked. So the hundreds of megabytes the Delaunay tetrahedralisation of 1M points
//! frees stayed in the process (or not) depending on which temporaries came before it: the
//! peak of the same run moved between 0.97 and 1.47 GB with the order of a few allocations.

/// Returns the free pages of every glibc arena to the system (a no-op elsewhere).
pub fn return_freed_memory() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    {
        extern "C" {
            fn malloc_trim(pad: usize) -> std::ffi::c_int;
        }
        // SAFETY: malloc_trim only releases memory no allocation holds; it has no
        // preconditions and is thread-safe.
        unsafe {
            malloc_trim(0);
        }
    }
}
