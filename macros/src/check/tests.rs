//! Unit tests of the checks on `parse_quote!` declarations.

use super::check;
use crate::model::Role;
use crate::parse::ModelDecl;
use syn::parse_quote;

fn errors(decl: ModelDecl) -> Vec<String> {
    match check(&decl) {
        Ok(_) => Vec::new(),
        Err(e) => e.errors.into_iter().map(|e| e.to_string()).collect(),
    }
}

/// Asserts that one of `errs` contains `expected`.
#[track_caller]
fn has(errs: &[String], expected: &str) {
    assert!(
        errs.iter().any(|m| m.contains(expected)),
        "missing {expected:?} in {errs:#?}"
    );
}

#[test]
fn a_valid_model_checks() {
    let decl: ModelDecl = parse_quote! {
        struct Lever {
            params { m: 1.0, j: 2.0, k: 3.0, l: [0.5, -0.5], xp: 0.0 }
            dofs { y: mass(m), theta: inertia(j), z[2]: mass(m) }
            inputs { w[2]: displacement, u: force }
            elements {
                for i in 0..2 { tyre[i]: spring(k) between y + l[i]*theta, z[i]; spring(k) between z[i], w[i]; }
                force(u) on y + xp*theta;
            }
            outputs { d0: deflection(tyre[0]), f1: force(tyre[1]), a: acc(y) - vel(w[0]) }
        }
    };
    let model = check(&decl).map_err(|e| e.errors.to_string());
    let model = model.as_ref().map_err(String::as_str);
    assert!(model.is_ok(), "{model:?}", model = model.err());
    let model = model.ok().into_iter().next();
    let Some(model) = model else { return };
    assert_eq!(model.n(), 4);
    assert_eq!(model.coords[3].name, "z[1]");
    assert_eq!(model.elements.len(), 5);
    assert_eq!(model.params[0].role, Role::Positive);
    assert_eq!(model.params[3].role, Role::Finite);
    assert_eq!(model.params[4].role, Role::Finite);
    let decl: ModelDecl = parse_quote! {
        struct Ratio {
            params { m: 1.0, k: 1.0, a: 2.0, b: 0.5 }
            dofs { y: mass(m), theta: inertia(m) }
            elements { spring(k) on y; spring(k/b) on y + theta*a/b; }
        }
    };
    let roles: Vec<Role> = check(&decl)
        .map(|m| m.params.iter().map(|p| p.role).collect())
        .unwrap_or_default();
    // `b` divides a stiffness (positive wins), `a` is a plain lever arm
    assert_eq!(
        roles,
        [Role::Positive, Role::Positive, Role::Finite, Role::Positive]
    );
    let decl: ModelDecl = parse_quote! {
        struct Ratio {
            params { m: 1.0, k: 1.0, a: 2.0, b: 0.5 }
            dofs { y: mass(m), theta: inertia(m) }
            elements { spring(k) on y; spring(k) on y + theta*a/b; }
        }
    };
    let roles: Vec<Role> = check(&decl)
        .map(|m| m.params.iter().map(|p| p.role).collect())
        .unwrap_or_default();
    assert_eq!(
        roles,
        [Role::Positive, Role::Positive, Role::Finite, Role::NonZero]
    );
}

#[test]
fn all_errors_are_reported_at_once() {
    let errs = errors(parse_quote! {
        struct Bad {
            params { m: 1.0, k: "stiff", m: 2.0 }
            dofs { x: mass(m), y: mass(q) }
            inputs { w: displacement, u: force }
            elements {
                spring(k9) between x, y;
                spring(m) between x, x;
                damper(m) between x*y, w;
                force(w) on x;
            }
        }
    });
    let expect = [
        "non-numeric default",
        "duplicate name `m`",
        "unknown parameter `q`",
        "unknown parameter `k9`",
        "its two ports are the same",
        "nonlinear term",
        "`w` is a displacement input",
    ];
    for e in expect {
        assert!(
            errs.iter().any(|m| m.contains(e)),
            "missing {e:?} in {errs:#?}"
        );
    }
    // no follow-up noise about connectivity after elements failed
    assert!(
        !errs.iter().any(|m| m.contains("not connected")),
        "{errs:#?}"
    );
}

#[test]
fn unused_inputs_are_reported_beside_name_errors() {
    // one pass: the unknown names and the unused input together; an input
    // written in an element with errors (`w`, in a loop too) is used
    let errs = errors(parse_quote! {
        struct Partial {
            params { m: 1.0, k: 1.0 }
            dofs { x: mass(m), z[2]: mass(m) }
            inputs { w: displacement, v[2]: displacement, idle: displacement, push: force }
            elements {
                spring(kk) between x, w;
                for i in 0..2 { spring(k) between z[i], v[i] + q; }
                force(push) on y;
            }
        }
    });
    assert_eq!(
        errs,
        [
            "spring: unknown parameter `kk`",
            "spring: unknown name `q`: not a coordinate, parameter or input",
            "force: unknown name `y`: not a coordinate, parameter or input",
            "displacement input `idle` is not used by any element",
        ]
    );
}

#[test]
fn structural_errors() {
    let errs = errors(parse_quote! {
        struct Loose {
            params { m: 1.0, k: 1.0 }
            dofs { x: mass(m), free: mass(m), ghost: coordinate }
            inputs { w: displacement }
            elements { spring(k) between x, ghost; spring(k) on x; }
        }
    });
    has(&errs, "`free` is not connected");
    has(&errs, "`ghost` has no inertia");
    has(&errs, "input `w` is not used");
}

#[test]
fn index_and_loop_errors() {
    let errs = errors(parse_quote! {
        struct Idx {
            params { m: 1.0, k: 1.0, l: [1.0, 2.0] }
            dofs { x[3]: mass(m), y: mass(m) }
            elements {
                for i in 0..3 { spring(k) between x[i], x[i + 1]; }
                spring(k) between y[0], x[0];
                spring(k) between x, y;
                spring(k) between y + l*x[0], x[1];
                for j in 3..3 { spring(k) on y; }
            }
        }
    });
    for e in [
        "index 3 out of range for `x` of length 3 (at i = 2)",
        "`y` is not an array or a family",
        "family `x` used without an index",
        "array parameter `l` used without an index",
        "loop bounds: empty range",
    ] {
        assert!(
            errs.iter().any(|m| m.contains(e)),
            "missing {e:?} in {errs:#?}"
        );
    }
    // the loop error is reported once, not once per iteration
    assert_eq!(
        errs.iter().filter(|m| m.contains("out of range")).count(),
        1
    );
}

#[test]
fn output_loops_and_docs() {
    let decl: ModelDecl = parse_quote! {
        struct Track {
            params { m: 1.0, k: 1.0 }
            dofs {
                /// Road wheels
                wheel[3]: mass(m),
            }
            inputs { a[3]: displacement }
            elements { for i in 0..3 { tyre[i]: spring(k) between wheel[i], a[i]; } }
            outputs {
                /// Tyre forces
                for i in 0..3 { tyre_force[i]: force(tyre[i]), }
                first: wheel[0]
            }
        }
    };
    let model = check(&decl).map_err(|e| e.errors.to_string());
    let Ok(model) = model else {
        panic!("{:?}", model.err())
    };
    let names: Vec<&str> = model.outputs.iter().map(|o| o.name.as_str()).collect();
    assert_eq!(
        names,
        ["tyre_force[0]", "tyre_force[1]", "tyre_force[2]", "first"]
    );
    assert_eq!(model.declared[0].name, "wheel[3]");
    assert_eq!(model.declared[0].doc, "Road wheels");
    let errs = errors(parse_quote! {
        struct Dup {
            params { m: 1.0, k: 1.0 }
            dofs { x: mass(m) }
            elements { spring(k) on x; }
            outputs { y[0]: x, y[0]: x, z: x, z: x }
        }
    });
    has(&errs, "duplicate output `y[0]`");
    has(&errs, "duplicate output `z`");
}

#[test]
fn sections_are_checked() {
    let errs = errors(parse_quote! { struct Empty {} });
    has(&errs, "is empty");
    let errs = errors(parse_quote! {
        struct Twice { params { m: 1.0 } params { k: 1.0 } dofs { x: mass(m) } }
    });
    has(&errs, "duplicate section `params`");
    has(&errs, "missing section `elements`");
}

#[test]
fn coefficients_are_positive_at_the_defaults() {
    let errs = errors(parse_quote! {
        struct Net {
            params { m1: 1.0, m2: 2.0, k: 1.0, l: -0.5 }
            dofs { x: mass(m1 - m2), y: mass(m2) }
            elements { spring(k*l + k) on x; spring(k - 2*k*l*l) between x, y; }
        }
    });
    has(
        &errs,
        "dof `x`: coefficient must be positive, it is -1 at the defaults",
    );
    assert_eq!(errs.len(), 1, "{errs:#?}");
    let decl: ModelDecl = parse_quote! {
        struct Net {
            params { m1: 2.0, m2: 1.0, k: 1.0 }
            dofs { x: mass(m1 - m2) }
            elements { spring(k) on x; spring(k + m1) on x; spring(m1 + k) on x; spring(2*k) on x; }
        }
    };
    let sums = check(&decl).map(|m| m.constraints.len()).ok();
    // `m1 - m2` and `k + m1` once (written twice); a product is covered by the roles
    assert_eq!(sums, Some(2));
}

#[test]
fn defaults_that_change_on_rounding_are_rejected() {
    let errs = errors(parse_quote! {
        struct D {
            params { m: 1.0, a: 1e-400, b: 2.5e-310, c: 0.0e-400, d: -0.0, e: 1e-300 }
            dofs { x: mass(m) }
            elements { spring(m) on x; }
        }
    });
    has(&errs, "parameter `a`: default underflows to zero");
    has(&errs, "parameter `b`: default is subnormal");
    assert_eq!(errs.len(), 2, "{errs:#?}");
}

#[test]
fn divisors_zero_at_the_defaults_are_rejected() {
    let errs = errors(parse_quote! {
        struct D {
            params { m: 1.0, k: 1.0, l: 0.0, r: 2.0 }
            dofs { x: mass(m), y: mass(m) }
            elements { spring(k) between x / l, y; tip: spring(k) on y + x / r; }
            outputs { o: y / l, f: force(tip) }
        }
    });
    has(
        &errs,
        "spring: port is not finite at the defaults (a divisor is zero there)",
    );
    has(
        &errs,
        "output `o`: not finite at the defaults (a divisor is zero there)",
    );
    assert_eq!(errs.len(), 2, "{errs:#?}");
}

#[test]
fn loop_variables_do_not_shadow() {
    let errs = errors(parse_quote! {
        struct S {
            params { m: 1.0, k: 1.0 }
            dofs { x[3]: mass(m) }
            elements {
                for x in 0..2 { spring(k) on x[0]; }
                for i in 0..2 { for i in 0..2 { spring(k) on x[i]; } }
            }
        }
    });
    has(&errs, "loop variable `x` shadows a coordinate");
    has(
        &errs,
        "loop variable `i` shadows the variable of an enclosing loop",
    );
}

#[test]
fn ports_that_cancel_are_rejected_but_the_written_ground_is_not() {
    let errs = errors(parse_quote! {
        struct P {
            params { m: 1.0, k: 1.0 }
            dofs { x: mass(m), y: mass(m) }
            elements { spring(k) between x, 0; spring(k) between y, 0.0; spring(k) on 0*x; mass(m) at y - y; }
        }
    });
    has(&errs, "spring: port `0 * x` cancels to zero");
    has(&errs, "mass: port `y - y` cancels to zero");
    assert_eq!(errs.len(), 2, "{errs:#?}");
}

#[test]
fn the_loop_budget_is_checked_before_expanding() {
    let start = std::time::Instant::now();
    let errs = errors(parse_quote! {
        struct B {
            params { m: 1.0, k: 1.0 }
            dofs { x: mass(m) }
            elements {
                spring(k) on x;
                for i in 0..100000 { for j in 0..100000 { for l in 0..100000 { spring(k) on x; } } }
            }
        }
    });
    has(&errs, "loop over `j`: more than 1000000 iterations");
    assert_eq!(errs.len(), 1, "{errs:#?}");
    assert!(start.elapsed().as_secs_f64() < 1.0, "{:?}", start.elapsed());
    // bounds that depend on outer variables are bounded over their ranges
    let errs = errors(parse_quote! {
        struct T {
            params { m: 1.0, k: 1.0 }
            dofs { x[1000]: mass(m) }
            elements { spring(k) on x[0]; for i in 0..999 { for j in i..i + 1 { spring(k) between x[j], x[j + 1]; } } }
        }
    });
    assert_eq!(errs, Vec::<String>::new());
}

#[test]
fn inerters_add_inertia_and_stay_off_inputs() {
    let decl: ModelDecl = parse_quote! {
        struct I {
            params { k: 1.0, b: 2.0 }
            dofs { x: coordinate, y: coordinate }
            elements { spring(k) on x; spring(k) between x, y; inerter(b) on x; inerter(b) between x, y; }
        }
    };
    let roles = check(&decl).map(|m| m.params.iter().map(|p| p.role).collect::<Vec<_>>());
    assert_eq!(roles.ok(), Some(vec![Role::Positive, Role::Positive]));
    let errs = errors(parse_quote! {
        struct J {
            params { m: 1.0, k: 1.0, b: 2.0 }
            dofs { x: mass(m) }
            inputs { w: displacement }
            elements { spring(k) between x, w; inerter(b) on x + w; inerter(b, k) on x; }
        }
    });
    has(
        &errs,
        "inerter: an inerter on a displacement input would need its acceleration",
    );
    has(&errs, "inerter: takes one argument");
}
