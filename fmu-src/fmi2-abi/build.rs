fn main() {
    println!("cargo:rerun-if-changed=csrc/logger_shim.c");
    cc::Build::new()
        .file("csrc/logger_shim.c")
        .std("c11")
        .warnings(true)
        .compile("fmi2_logger_shim");
}
