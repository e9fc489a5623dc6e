//! Grammar of `model!`: tokens to an abstract syntax tree.
//!
//! The tree keeps every token the user wrote, so later stages can put their
//! errors on the offending one. Expressions (parameter defaults, coefficients,
//! ports, outputs, indices) are kept as `syn::Expr` here and given meaning in
//! `check`. Each `Parse` impl documents the production it parses.

use syn::parse::{Parse, ParseStream};
use syn::punctuated::Punctuated;
use syn::{Attribute, Expr, Ident, Token, Visibility, braced, bracketed, parenthesized};

mod recover;
pub use recover::{Parsed, parse_input};

/// Parses one of several alternatives, each led by a keyword: peeks the
/// keywords in order, consumes the one found (binding it to the arm's
/// pattern) and yields `Ok(arm)`; if none is there, fails with syn's
/// "expected one of ..." listing every keyword, at the offending token.
macro_rules! one_of {
    ($input:expr, { $($kw:path => |$token:pat_param| $arm:expr),+ $(,)? }) => {{
        let input: ParseStream = $input;
        let look = input.lookahead1();
        $(
            if look.peek($kw) {
                let $token: $kw = input.parse()?;
                Ok($arm)
            } else
        )+
        {
            Err(look.error())
        }
    }};
}

/// Keywords of the language. They are ordinary identifiers to Rust, so they
/// stay usable as names outside the position where they are keywords.
pub mod kw {
    syn::custom_keyword!(params);
    syn::custom_keyword!(dofs);
    syn::custom_keyword!(inputs);
    syn::custom_keyword!(elements);
    syn::custom_keyword!(outputs);
    syn::custom_keyword!(mass);
    syn::custom_keyword!(inertia);
    syn::custom_keyword!(coordinate);
    syn::custom_keyword!(displacement);
    syn::custom_keyword!(force);
    syn::custom_keyword!(spring);
    syn::custom_keyword!(damper);
    syn::custom_keyword!(spring_damper);
    syn::custom_keyword!(inerter);
    syn::custom_keyword!(endstop);
    syn::custom_keyword!(between);
    syn::custom_keyword!(on);
    syn::custom_keyword!(at);
}

/// ```text
/// Input := ModelDecl+
/// ```
pub struct Input {
    pub models: Vec<ModelDecl>,
}

impl Parse for Input {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let mut models = vec![input.parse()?];
        while !input.is_empty() {
            models.push(input.parse()?);
        }
        Ok(Input { models })
    }
}

/// ```text
/// ModelDecl := OuterAttribute* Visibility `struct` Ident `{` Section* `}`
/// ```
pub struct ModelDecl {
    pub attrs: Vec<Attribute>,
    pub vis: Visibility,
    pub name: Ident,
    pub sections: Vec<Section>,
}

impl Parse for ModelDecl {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let attrs = input.call(Attribute::parse_outer)?;
        let vis = input.parse()?;
        input.parse::<Token![struct]>()?;
        let name = input.parse()?;
        let body;
        braced!(body in input);
        let mut sections = Vec::new();
        while !body.is_empty() {
            sections.push(body.parse()?);
        }
        Ok(ModelDecl {
            attrs,
            vis,
            name,
            sections,
        })
    }
}

/// ```text
/// Section := `params`   `{` (ParamDecl),*  `}`
///          | `dofs`     `{` (DofDecl),*    `}`
///          | `inputs`   `{` (InputDecl),*  `}`
///          | `elements` `{` ElementItem*   `}`
///          | `outputs`  `{` (OutputItem),* `}`
/// ```
pub enum Section {
    Params(kw::params, Vec<ParamDecl>),
    Dofs(kw::dofs, Vec<DofDecl>),
    Inputs(kw::inputs, Vec<InputDecl>),
    Elements(kw::elements, Vec<ElementItem>),
    Outputs(kw::outputs, Vec<OutputItem>),
}

impl Section {
    /// The section's keyword as written, with its span (for duplicate reports).
    pub fn keyword(&self) -> (&'static str, proc_macro2::Span) {
        match self {
            Section::Params(k, _) => ("params", k.span),
            Section::Dofs(k, _) => ("dofs", k.span),
            Section::Inputs(k, _) => ("inputs", k.span),
            Section::Elements(k, _) => ("elements", k.span),
            Section::Outputs(k, _) => ("outputs", k.span),
        }
    }
}

/// `{ content }`, with `content` parsed by `parse_content`.
fn braced_with<T>(
    input: ParseStream,
    parse_content: fn(ParseStream) -> syn::Result<T>,
) -> syn::Result<T> {
    let content;
    braced!(content in input);
    parse_content(&content)
}

/// `T (, T)* ,?` or nothing, up to the end of `input`.
fn comma_separated<T: Parse>(input: ParseStream) -> syn::Result<Vec<T>> {
    Ok(Punctuated::<T, Token![,]>::parse_terminated(input)?
        .into_iter()
        .collect())
}

impl Parse for Section {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        one_of!(input, {
            kw::params => |k| Section::Params(k, braced_with(input, comma_separated)?),
            kw::dofs => |k| Section::Dofs(k, braced_with(input, comma_separated)?),
            kw::inputs => |k| Section::Inputs(k, braced_with(input, comma_separated)?),
            kw::elements => |k| Section::Elements(k, braced_with(input, parse_items)?),
            kw::outputs => |k| Section::Outputs(k, braced_with(input, parse_outputs)?),
        })
    }
}

/// ```text
/// ParamDecl := OuterAttribute* Ident `:` Expr      // a number, or `[` numbers `]`
/// ```
pub struct ParamDecl {
    pub attrs: Vec<Attribute>,
    pub name: Ident,
    pub value: Expr,
}

impl Parse for ParamDecl {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let attrs = input.call(Attribute::parse_outer)?;
        let name = input.parse()?;
        input.parse::<Token![:]>()?;
        let value = input.parse()?;
        Ok(ParamDecl { attrs, name, value })
    }
}

/// ```text
/// Family := `[` Expr `]`      // an integer literal: the number of members
/// ```
fn parse_family(input: ParseStream) -> syn::Result<Option<Expr>> {
    if input.peek(syn::token::Bracket) {
        let size;
        bracketed!(size in input);
        Ok(Some(size.parse()?))
    } else {
        Ok(None)
    }
}

/// ```text
/// Declarator := OuterAttribute* Ident Family? `:`
/// ```
/// The head shared by coordinates, inputs and outputs: doc comments, the
/// name and the family size (for an output, the member index).
fn parse_declarator(input: ParseStream) -> syn::Result<(Vec<Attribute>, Ident, Option<Expr>)> {
    let docs = input.call(Attribute::parse_outer)?;
    let name = input.parse()?;
    let family = parse_family(input)?;
    input.parse::<Token![:]>()?;
    Ok((docs, name, family))
}

/// ```text
/// DofDecl := OuterAttribute* Ident Family? `:` DofKind
/// DofKind := `mass` `(` Expr `)` | `inertia` `(` Expr `)` | `coordinate`
/// ```
pub struct DofDecl {
    pub docs: Vec<Attribute>,
    pub name: Ident,
    pub family: Option<Expr>,
    pub kind: DofKind,
}

pub enum DofKind {
    Mass(Expr),
    Inertia(Expr),
    Coordinate,
}

/// `( Expr )`
fn parenthesized_expr(input: ParseStream) -> syn::Result<Expr> {
    let content;
    parenthesized!(content in input);
    content.parse()
}

impl Parse for DofDecl {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let (docs, name, family) = parse_declarator(input)?;
        let kind = one_of!(input, {
            kw::mass => |_| DofKind::Mass(parenthesized_expr(input)?),
            kw::inertia => |_| DofKind::Inertia(parenthesized_expr(input)?),
            kw::coordinate => |_| DofKind::Coordinate,
        })?;
        Ok(DofDecl {
            docs,
            name,
            family,
            kind,
        })
    }
}

/// ```text
/// InputDecl := OuterAttribute* Ident Family? `:` (`displacement` | `force`)
/// ```
pub struct InputDecl {
    pub docs: Vec<Attribute>,
    pub name: Ident,
    pub family: Option<Expr>,
    pub kind: InputKind,
}

#[derive(Clone, Copy, PartialEq, Eq)]
pub enum InputKind {
    Displacement,
    Force,
}

impl Parse for InputDecl {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let (docs, name, family) = parse_declarator(input)?;
        let kind = one_of!(input, {
            kw::displacement => |_| InputKind::Displacement,
            kw::force => |_| InputKind::Force,
        })?;
        Ok(InputDecl {
            docs,
            name,
            family,
            kind,
        })
    }
}

/// ```text
/// ElementItem := ElementDecl | ForLoop       // one after another, no separator
/// ```
pub enum ElementItem {
    Element(Box<ElementDecl>),
    For(Box<ForLoop>),
}

fn parse_items(input: ParseStream) -> syn::Result<Vec<ElementItem>> {
    let mut items = Vec::new();
    while !input.is_empty() {
        if input.peek(Token![for]) {
            items.push(ElementItem::For(Box::new(input.parse()?)));
        } else {
            items.push(ElementItem::Element(Box::new(input.parse()?)));
        }
    }
    Ok(items)
}

/// ```text
/// LoopHeader := `for` Ident `in` Expr      // Expr: `a..b` or `a..=b`
/// ```
/// The head of a loop over elements or outputs; its body follows in braces.
pub struct LoopHeader {
    pub var: Ident,
    pub range: Expr,
}

impl Parse for LoopHeader {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        input.parse::<Token![for]>()?;
        let var = input.parse()?;
        input.parse::<Token![in]>()?;
        // the body's `{` ends the range rather than starting a struct literal
        let range = Expr::parse_without_eager_brace(input)?;
        Ok(LoopHeader { var, range })
    }
}

/// ```text
/// ForLoop := LoopHeader `{` ElementItem* `}`
/// ```
pub struct ForLoop {
    pub header: LoopHeader,
    pub body: Vec<ElementItem>,
}

impl Parse for ForLoop {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        Ok(ForLoop {
            header: input.parse()?,
            body: braced_with(input, parse_items)?,
        })
    }
}

/// ```text
/// ElementDecl    := Label? ElementKeyword `(` (Expr),* `)` Connection `;`
/// Label          := Ident (`[` Expr `]`)? `:`
/// ElementKeyword := `spring` | `damper` | `spring_damper` | `inerter` | `force` | `mass` | `endstop`
/// Connection     := `between` Expr `,` Expr | `on` Expr | `at` Expr
/// ```
pub struct ElementDecl {
    pub label: Option<Label>,
    pub kind: ElementKeyword,
    pub kind_span: proc_macro2::Span,
    pub args: Vec<Expr>,
    pub args_span: proc_macro2::Span,
    pub connection: Connection,
    pub semi: Token![;],
}

pub struct Label {
    pub name: Ident,
    pub index: Option<Expr>,
}

/// The element keyword as written, the end-stop's two forms told apart by
/// their argument count; its meaning is `element::ElementKind`.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum ElementKeyword {
    Spring,
    Damper,
    SpringDamper,
    Inerter,
    Force,
    Mass,
    /// `endstop(k, c, gap)`: the same clearance on both sides.
    EndStop,
    /// `endstop(k, c, lower, upper)`: a clearance of its own on each side.
    EndStopAsymmetric,
}

impl ElementKeyword {
    pub fn keyword(self) -> &'static str {
        match self {
            ElementKeyword::Spring => "spring",
            ElementKeyword::Damper => "damper",
            ElementKeyword::SpringDamper => "spring_damper",
            ElementKeyword::Inerter => "inerter",
            ElementKeyword::Force => "force",
            ElementKeyword::Mass => "mass",
            ElementKeyword::EndStop | ElementKeyword::EndStopAsymmetric => "endstop",
        }
    }
}

pub enum Connection {
    Between(Expr, Expr),
    On(Expr),
    At(kw::at, Expr),
}

impl Parse for Connection {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        one_of!(input, {
            kw::between => |_| {
                let first = input.parse()?;
                input.parse::<Token![,]>()?;
                Connection::Between(first, input.parse()?)
            },
            kw::on => |_| Connection::On(input.parse()?),
            kw::at => |at| Connection::At(at, input.parse()?),
        })
    }
}

/// A label is an identifier followed by `:` or `[`; `a::b` is a path, not a label.
fn parse_label(input: ParseStream) -> syn::Result<Option<Label>> {
    let is_label = input.peek(Ident)
        && (input.peek2(Token![:]) || input.peek2(syn::token::Bracket))
        && !input.peek2(Token![::]);
    if !is_label {
        return Ok(None);
    }
    let name = input.parse()?;
    let index = parse_family(input)?;
    input.parse::<Token![:]>()?;
    Ok(Some(Label { name, index }))
}

fn parse_kind(input: ParseStream) -> syn::Result<(ElementKeyword, proc_macro2::Span)> {
    let span = input.span();
    let kind = one_of!(input, {
        kw::spring_damper => |_| ElementKeyword::SpringDamper,
        kw::spring => |_| ElementKeyword::Spring,
        kw::damper => |_| ElementKeyword::Damper,
        kw::inerter => |_| ElementKeyword::Inerter,
        kw::force => |_| ElementKeyword::Force,
        kw::mass => |_| ElementKeyword::Mass,
        kw::endstop => |_| ElementKeyword::EndStop,
    })?;
    Ok((kind, span))
}

impl Parse for ElementDecl {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let label = parse_label(input)?;
        let (kind, kind_span) = parse_kind(input)?;
        let content;
        let paren = parenthesized!(content in input);
        let args: Vec<Expr> = comma_separated(&content)?;
        // `endstop` takes one clearance or two (lower, upper); beyond three
        // arguments a wrong count is reported against the two-clearance form
        let kind = match kind {
            ElementKeyword::EndStop if args.len() >= 4 => ElementKeyword::EndStopAsymmetric,
            other => other,
        };
        let connection = input.parse()?;
        let semi = input.parse()?;
        Ok(ElementDecl {
            label,
            kind,
            kind_span,
            args,
            args_span: paren.span.join(),
            connection,
            semi,
        })
    }
}

/// ```text
/// OutputItem := OutputDecl | OutputLoop
/// OutputDecl := OuterAttribute* Ident (`[` Expr `]`)? `:` Expr
/// OutputLoop := OuterAttribute* LoopHeader `{` (OutputItem),* `}`
/// ```
/// Items are separated by commas; the comma after a loop's `}` is optional.
pub enum OutputItem {
    Output(Box<OutputDecl>),
    For(Box<OutputLoop>),
}

pub struct OutputDecl {
    pub docs: Vec<Attribute>,
    pub name: Ident,
    pub index: Option<Expr>,
    pub expr: Expr,
}

pub struct OutputLoop {
    /// Doc comments before `for`, for the outputs inside that have none.
    pub docs: Vec<Attribute>,
    pub header: LoopHeader,
    pub body: Vec<OutputItem>,
}

fn parse_outputs(input: ParseStream) -> syn::Result<Vec<OutputItem>> {
    let mut items = Vec::new();
    while !input.is_empty() {
        let ahead = input.fork();
        ahead.call(Attribute::parse_outer)?;
        if ahead.peek(Token![for]) {
            items.push(OutputItem::For(Box::new(OutputLoop {
                docs: input.call(Attribute::parse_outer)?,
                header: input.parse()?,
                body: braced_with(input, parse_outputs)?,
            })));
            if input.peek(Token![,]) {
                input.parse::<Token![,]>()?;
            }
            continue;
        }
        items.push(OutputItem::Output(Box::new(input.parse()?)));
        if input.is_empty() {
            break;
        }
        input.parse::<Token![,]>()?;
    }
    Ok(items)
}

impl Parse for OutputDecl {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let (docs, name, index) = parse_declarator(input)?;
        let expr = input.parse()?;
        Ok(OutputDecl {
            docs,
            name,
            index,
            expr,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::{Connection, ElementItem, ElementKeyword, Input, Section};
    use syn::parse_quote;

    #[test]
    fn parses_the_crew_seat() {
        let input: Input = syn::parse2(crate::fixtures::crew_seat(quote::quote!(travel: u1 - u2)))
            .expect("the fixture parses");
        let model = &input.models[0];
        assert_eq!(model.name, "CrewSeat");
        assert_eq!(model.sections.len(), 5);
        let Section::Elements(_, items) = &model.sections[3] else {
            panic!("elements expected")
        };
        assert_eq!(items.len(), 5);
    }

    #[test]
    fn parses_labels_loops_and_point_masses() {
        let input: Input = parse_quote! {
            struct Chain {
                params { k: 1.0, m: 1.0, l: [1.0, 2.0] }
                dofs { x[3]: mass(m), theta: coordinate }
                elements {
                    first: spring(k) on x[0];
                    for i in 0..2 { spring_damper(k, m) between x[i], x[i + 1]; }
                    mass(m) at x[0] + l[1]*theta;
                }
            }
        };
        let Section::Elements(_, items) = &input.models[0].sections[2] else {
            panic!()
        };
        let ElementItem::Element(first) = &items[0] else {
            panic!()
        };
        assert_eq!(
            first.label.as_ref().map(|l| l.name.to_string()),
            Some("first".into())
        );
        assert!(matches!(first.connection, Connection::On(..)));
        let ElementItem::For(lp) = &items[1] else {
            panic!()
        };
        assert_eq!(lp.header.var, "i");
        assert_eq!(lp.body.len(), 1);
        let ElementItem::Element(pm) = &items[2] else {
            panic!()
        };
        assert_eq!(pm.kind, ElementKeyword::Mass);
    }

    #[test]
    fn unknown_element_kind_lists_the_alternatives() {
        let err = syn::parse2::<Input>(quote::quote! {
            struct A { elements { bolt(k) between x, y; } }
        })
        .err()
        .map(|e| e.to_string())
        .unwrap_or_default();
        assert!(err.contains("expected one of"), "{err}");
        assert!(err.contains("`spring`"), "{err}");
    }
}
