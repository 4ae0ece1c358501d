//! Compiles the cxx bridge and drives CMake on cpp/, which finds CGAL, Embree and OpenMesh.
use std::env;
use std::path::PathBuf;

fn main() {
    let out = PathBuf::from(env::var("OUT_DIR").expect("cargo sets OUT_DIR"));

    // The bridge first: it also generates the headers the CMake library includes.
    cxx_build::bridge("src/kernel/ffi.rs")
        .std("c++17")
        .flag_if_supported("-frounding-math")
        .flag_if_supported("-O2")
        .compile("carcase_bridge");

    let bridge = out.join("cxxbridge");
    let includes = format!(
        "{};{}",
        bridge.join("include").display(),
        bridge.join("crate").display()
    );
    // Always -O2: CGAL's algorithms are several times slower unoptimised.
    let dst = cmake::Config::new("cpp")
        .define("CXXBRIDGE_INCLUDE", includes)
        .profile("Release")
        .build_target("carcase_kernel")
        .build();
    println!(
        "cargo:rustc-link-search=native={}",
        dst.join("build").display()
    );
    println!("cargo:rustc-link-lib=static=carcase_kernel");
    for lib in ["embree3", "OpenMeshCore", "gmp", "mpfr", "stdc++"] {
        println!("cargo:rustc-link-lib=dylib={lib}");
    }
    for file in [
        "cpp/CMakeLists.txt",
        "cpp/kernel.h",
        "cpp/predicates.cpp",
        "cpp/mesh_index.cpp",
        "cpp/openmesh_io.cpp",
        "cpp/baselines_afsr.cpp",
        "cpp/baselines_delaunay.cpp",
        "cpp/delaunay.cpp",
        "cpp/fixed_insphere.h",
        "src/kernel/ffi.rs",
    ] {
        println!("cargo:rerun-if-changed={file}");
    }
}
