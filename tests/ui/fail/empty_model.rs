lumped::model! {
    pub struct Nothing {}
}
fn main() {}
