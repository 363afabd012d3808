//! Size fields: the longest edge wanted at a point, `size(x, y)`, written as an expression
//! (`0.02 + 0.1*hypot(x-1, y)`) and evaluated by a small parser of our own — no `eval`, no
//! loops, no names but `x`, `y`, `pi`, `e` and the functions listed in [`FUNCTIONS`], so any
//! text a page or a file supplies is safe to run.
//!
//! The refiner splits a triangle whose edge is longer than the field at the edge's midpoint
//! (what Triangle's `triunsuitable` does when compiled with `-u`, without recompiling). The
//! field is clamped below by a floor (by default a thousandth of the domain's diagonal), so
//! refinement ends wherever the expression goes to zero or below: the floor is reported.

/// The functions an expression may call, with their number of arguments.
pub const FUNCTIONS: &[(&str, usize)] = &[
    ("abs", 1),
    ("sqrt", 1),
    ("exp", 1),
    ("ln", 1),
    ("log", 1),
    ("log10", 1),
    ("sin", 1),
    ("cos", 1),
    ("tan", 1),
    ("atan", 1),
    ("floor", 1),
    ("ceil", 1),
    ("hypot", 2),
    ("atan2", 2),
    ("pow", 2),
    ("min", 2),
    ("max", 2),
];

#[derive(Clone, Debug, PartialEq)]
enum Node {
    Num(f64),
    X,
    Y,
    Neg(Box<Node>),
    Bin(u8, Box<Node>, Box<Node>),
    Call(&'static str, Vec<Node>),
}

/// A parsed size expression.
#[derive(Clone, Debug, PartialEq)]
pub struct SizeExpr {
    text: String,
    root: Node,
}

const MAX_LEN: usize = 4096;
const MAX_DEPTH: usize = 64;

struct Parser<'a> {
    s: &'a [u8],
    i: usize,
    depth: usize,
}

impl SizeExpr {
    /// Parses `text`; the error names the position and what was expected there.
    pub fn parse(text: &str) -> Result<SizeExpr, String> {
        if text.len() > MAX_LEN {
            return Err(format!(
                "size: the expression is longer than {MAX_LEN} characters"
            ));
        }
        let mut p = Parser {
            s: text.as_bytes(),
            i: 0,
            depth: 0,
        };
        let root = p.sum()?;
        p.ws();
        if p.i < p.s.len() {
            return Err(p.err("an operator or the end"));
        }
        Ok(SizeExpr {
            text: text.to_string(),
            root,
        })
    }

    pub fn text(&self) -> &str {
        &self.text
    }

    /// The expression's value at `(x, y)` (NaN where it is undefined).
    pub fn eval(&self, x: f64, y: f64) -> f64 {
        eval(&self.root, x, y)
    }
}

fn eval(n: &Node, x: f64, y: f64) -> f64 {
    match n {
        Node::Num(v) => *v,
        Node::X => x,
        Node::Y => y,
        Node::Neg(a) => -eval(a, x, y),
        Node::Bin(op, a, b) => {
            let (a, b) = (eval(a, x, y), eval(b, x, y));
            match op {
                b'+' => a + b,
                b'-' => a - b,
                b'*' => a * b,
                b'/' => a / b,
                _ => a.powf(b),
            }
        }
        Node::Call(f, args) => {
            let a = eval(&args[0], x, y);
            let b = args.get(1).map_or(0.0, |n| eval(n, x, y));
            match *f {
                "abs" => a.abs(),
                "sqrt" => a.sqrt(),
                "exp" => a.exp(),
                "ln" | "log" => a.ln(),
                "log10" => a.log10(),
                "sin" => a.sin(),
                "cos" => a.cos(),
                "tan" => a.tan(),
                "atan" => a.atan(),
                "floor" => a.floor(),
                "ceil" => a.ceil(),
                "hypot" => a.hypot(b),
                "atan2" => a.atan2(b),
                "pow" => a.powf(b),
                "min" => a.min(b),
                _ => a.max(b),
            }
        }
    }
}

impl Parser<'_> {
    fn ws(&mut self) {
        while self.i < self.s.len() && self.s[self.i].is_ascii_whitespace() {
            self.i += 1;
        }
    }
    fn peek(&mut self) -> Option<u8> {
        self.ws();
        self.s.get(self.i).copied()
    }
    fn err(&self, what: &str) -> String {
        let near: String = String::from_utf8_lossy(&self.s[self.i.min(self.s.len())..])
            .chars()
            .take(12)
            .collect();
        if near.is_empty() {
            format!("size: {what} expected at the end of the expression")
        } else {
            format!(
                "size: {what} expected at character {} ('{near}')",
                self.i + 1
            )
        }
    }
    fn deeper(&mut self) -> Result<(), String> {
        self.depth += 1;
        if self.depth > MAX_DEPTH {
            return Err(format!(
                "size: the expression nests more than {MAX_DEPTH} deep"
            ));
        }
        Ok(())
    }
    fn sum(&mut self) -> Result<Node, String> {
        self.deeper()?;
        let mut a = self.product()?;
        while let Some(op @ (b'+' | b'-')) = self.peek() {
            self.i += 1;
            let b = self.product()?;
            a = Node::Bin(op, Box::new(a), Box::new(b));
        }
        self.depth -= 1;
        Ok(a)
    }
    fn product(&mut self) -> Result<Node, String> {
        let mut a = self.unary()?;
        while let Some(op @ (b'*' | b'/')) = self.peek() {
            self.i += 1;
            let b = self.unary()?;
            a = Node::Bin(op, Box::new(a), Box::new(b));
        }
        Ok(a)
    }
    fn unary(&mut self) -> Result<Node, String> {
        match self.peek() {
            Some(b'-') => {
                self.i += 1;
                self.deeper()?;
                let a = self.unary()?;
                self.depth -= 1;
                Ok(Node::Neg(Box::new(a)))
            }
            Some(b'+') => {
                self.i += 1;
                self.deeper()?;
                let a = self.unary()?;
                self.depth -= 1;
                Ok(a)
            }
            _ => self.power(),
        }
    }
    fn power(&mut self) -> Result<Node, String> {
        let a = self.atom()?;
        if self.peek() == Some(b'^') {
            self.i += 1;
            self.deeper()?;
            let b = self.unary()?; // right-associative: 2^3^2 = 2^9
            self.depth -= 1;
            return Ok(Node::Bin(b'^', Box::new(a), Box::new(b)));
        }
        Ok(a)
    }
    fn atom(&mut self) -> Result<Node, String> {
        match self.peek() {
            Some(b'(') => {
                self.i += 1;
                let a = self.sum()?;
                if self.peek() != Some(b')') {
                    return Err(self.err("')'"));
                }
                self.i += 1;
                Ok(a)
            }
            Some(c) if c.is_ascii_digit() || c == b'.' => {
                let start = self.i;
                while self.i < self.s.len()
                    && (self.s[self.i].is_ascii_digit() || self.s[self.i] == b'.')
                {
                    self.i += 1;
                }
                if self.i < self.s.len() && matches!(self.s[self.i], b'e' | b'E') {
                    let mut j = self.i + 1;
                    if j < self.s.len() && matches!(self.s[j], b'+' | b'-') {
                        j += 1;
                    }
                    if j < self.s.len() && self.s[j].is_ascii_digit() {
                        while j < self.s.len() && self.s[j].is_ascii_digit() {
                            j += 1;
                        }
                        self.i = j;
                    }
                }
                let t = std::str::from_utf8(&self.s[start..self.i]).unwrap_or("");
                t.parse().map(Node::Num).map_err(|_| {
                    self.i = start;
                    self.err("a number")
                })
            }
            Some(c) if c.is_ascii_alphabetic() => {
                let start = self.i;
                while self.i < self.s.len()
                    && (self.s[self.i].is_ascii_alphanumeric() || self.s[self.i] == b'_')
                {
                    self.i += 1;
                }
                let name = std::str::from_utf8(&self.s[start..self.i]).unwrap_or("");
                match name {
                    "x" => return Ok(Node::X),
                    "y" => return Ok(Node::Y),
                    "pi" => return Ok(Node::Num(std::f64::consts::PI)),
                    "e" => return Ok(Node::Num(std::f64::consts::E)),
                    _ => {}
                }
                let Some(&(f, n)) = FUNCTIONS.iter().find(|(f, _)| *f == name) else {
                    self.i = start;
                    let names: Vec<&str> = FUNCTIONS.iter().map(|f| f.0).collect();
                    return Err(format!(
                        "size: unknown name '{name}' at character {} (an expression may use x, y, pi, e and {})",
                        start + 1,
                        names.join(", ")
                    ));
                };
                if self.peek() != Some(b'(') {
                    return Err(self.err(&format!("'(' after {f}")));
                }
                self.i += 1;
                let mut args = vec![self.sum()?];
                while self.peek() == Some(b',') {
                    self.i += 1;
                    args.push(self.sum()?);
                }
                if self.peek() != Some(b')') {
                    return Err(self.err("')'"));
                }
                self.i += 1;
                if args.len() != n {
                    return Err(format!(
                        "size: {f} takes {n} argument{}, not {}",
                        if n == 1 { "" } else { "s" },
                        args.len()
                    ));
                }
                Ok(Node::Call(f, args))
            }
            _ => Err(self.err("a number, x, y, a function or '('")),
        }
    }
}

/// A size function of the caller's. Natively it may cross threads (a refiner stays `Send`); in
/// the browser (one thread) it may be a JavaScript callback, which is not.
#[cfg(not(target_arch = "wasm32"))]
pub type SizeFn = dyn Fn(f64, f64) -> f64 + Send + Sync;
/// A size function of the caller's (in the browser: a JavaScript callback may be one).
#[cfg(target_arch = "wasm32")]
pub type SizeFn = dyn Fn(f64, f64) -> f64;

/// A size field as the refiner uses it: an expression or a function of the caller's, and the
/// floor below which it is not followed.
#[derive(Clone)]
pub struct SizeField {
    f: std::sync::Arc<SizeFn>,
    pub floor: f64,
}

impl std::fmt::Debug for SizeField {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "SizeField {{ floor: {} }}", self.floor)
    }
}

impl SizeField {
    pub fn new(f: std::sync::Arc<SizeFn>, floor: f64) -> Self {
        SizeField { f, floor }
    }

    pub fn of_expr(e: SizeExpr, floor: f64) -> Self {
        SizeField::new(std::sync::Arc::new(move |x, y| e.eval(x, y)), floor)
    }

    /// The edge length wanted at `(x, y)`: the field's value, never below the floor (a
    /// value that is not a number counts as the floor).
    pub fn at(&self, x: f64, y: f64) -> f64 {
        let v = (self.f)(x, y);
        if v.is_nan() {
            self.floor
        } else {
            v.max(self.floor)
        }
    }
}
