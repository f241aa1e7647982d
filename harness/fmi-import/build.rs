fn main() {
    println!("cargo:rerun-if-changed=csrc/fmi1_logger.c");
    cc::Build::new().file("csrc/fmi1_logger.c").std("c11").warnings(true).compile("fmi1_logger");
}
