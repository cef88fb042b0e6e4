fn main() {
    let a = "x(t) = 10*exp(-t/4)*(cos(sqrt(15)*t/4) + sin(sqrt(15)*t/4)/sqrt(15))";
    let mut n = 0;
    for _ in 0..5000 {
        n += oscillate::syntax::parser::parse(std::hint::black_box(a)).map(|p| p.sides.len()).unwrap_or(0);
    }
    println!("{n}");
}
