//! Prints the TOML description of a serial chain with general geometry (the one the scaling tests and benches use):
//! `cargo run --release -p symdyn --example chain_description -- 20 > chain20.toml`, then
//! `symdyn gen chain20.toml --stats`.

#[path = "../tests/support/chains.rs"]
mod chains;

fn main() -> Result<(), String> {
    let arg = std::env::args().nth(1).ok_or("usage: chain_description JOINTS")?;
    let n: usize = arg.parse().map_err(|_| format!("`{arg}` is not a number of joints"))?;
    if n == 0 {
        return Err("a chain needs at least one joint".into());
    }
    print!("{}", chains::chain_toml(n, n as u64));
    Ok(())
}
