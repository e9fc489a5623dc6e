//! Outputs: names declared up front, loops unrolled, expressions lowered.

use std::collections::{BTreeSet, HashMap};

use super::Checker;
use super::doc_text;
use super::lower::{Context, Entity};
use crate::model::{Declared, Output, Site};
use crate::parse;

impl Checker {
    /// Declares every output name (a family once) before the elements are checked.
    pub(super) fn declare_outputs(
        &mut self,
        items: &[&parse::OutputItem],
        seen: &mut HashMap<String, bool>,
        inherited: &[syn::Attribute],
    ) {
        for item in items {
            match item {
                parse::OutputItem::Output(o) => {
                    let key = o.name.to_string();
                    let indexed = o.index.is_some();
                    match seen.get(&key) {
                        Some(true) if indexed => continue,
                        Some(_) => {
                            self.errors.at(&o.name, format!("duplicate output `{key}`"));
                            continue;
                        }
                        None => {}
                    }
                    seen.insert(key, indexed);
                    if self.declare(&o.name, Entity::Output) {
                        let shown = if indexed {
                            format!("{}[..]", o.name)
                        } else {
                            o.name.to_string()
                        };
                        let docs = if o.docs.is_empty() {
                            inherited
                        } else {
                            &o.docs
                        };
                        self.declared.push(Declared {
                            kind: "output",
                            name: shown,
                            doc: doc_text(docs),
                        });
                    }
                }
                parse::OutputItem::For(l) => {
                    let body: Vec<&parse::OutputItem> = l.body.iter().collect();
                    self.declare_outputs(&body, seen, &l.docs);
                }
            }
        }
    }

    pub(super) fn output_items(
        &mut self,
        items: &[&parse::OutputItem],
        out: &mut Vec<Output>,
        names: &mut BTreeSet<String>,
    ) {
        for item in items {
            match item {
                parse::OutputItem::Output(o) => {
                    if let Some(output) = self.output(o, names) {
                        out.push(output);
                    }
                }
                parse::OutputItem::For(l) => {
                    let body: Vec<&parse::OutputItem> = l.body.iter().collect();
                    self.unroll(&l.header.var, &l.header.range, |cx| {
                        cx.output_items(&body, out, names)
                    });
                }
            }
        }
    }

    fn output(&mut self, o: &parse::OutputDecl, names: &mut BTreeSet<String>) -> Option<Output> {
        let name = match &o.index {
            Some(ix) => {
                let i = self
                    .lowerer(Context::Coefficient, format!("output `{}`", o.name))
                    .integer(ix)?;
                format!("{}[{i}]", o.name)
            }
            None => o.name.to_string(),
        };
        let what = format!("output `{name}`");
        if !names.insert(name.clone()) {
            self.errors
                .at(&o.name, format!("duplicate output `{name}`"));
            return None;
        }
        let lin = self.lowerer(Context::Output, what.clone()).lower(&o.expr)?;
        if !lin.constant.is_zero() {
            self.errors
                .at(&o.expr, format!("{what}: constant term in an output"));
            return None;
        }
        if !self.finite_at_defaults(&lin.signals) {
            self.errors.at(
                &o.expr,
                format!("{what}: not finite at the defaults (a divisor is zero there)"),
            );
            return None;
        }
        let site = Site {
            first: o.name.span(),
            last: Site::of(&o.expr).last,
        };
        Some(Output {
            name,
            expr: lin.signals,
            site,
        })
    }
}
