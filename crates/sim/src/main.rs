//! The `dualtrack` command-line program.

fn main() {
    println!("dualtrack: subcommands arrive with the sim crate");
}
