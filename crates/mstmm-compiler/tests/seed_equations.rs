//! The booster in the seed's numbering reproduces the seed's overall transfer equation term by
//! term: every block of Eqs. (7), (8a)–(8g) and (9a)–(9b), the sums they enter, the cut
//! relations of Eq. (11), the sizes 16×32 → 16×28 → 16×16 of Eqs. (10) and (12), and the
//! block layout of U_all in Eqs. (10) and (12).
//!
//! Every expected line below was transcribed by hand from the seed (the MSTMM
//! virtual-cutting analysis of a core with strap-on boosters, Sect. 2.4) into the dump's plain-text notation (`U_4`,
//! `U_{5,I1}`, `H_{2,I1}`, `E_{11,I2}`; products separated by spaces). Where the seed's print
//! has a slip the line follows the mechanics and a comment cites the slip (docs/theory.md §7
//! lists them with their reasons). The test also checks the converse: every block the dump
//! defines is one of the seed's.

mod common;

use mstmm_compiler::{compile, Flavour};

fn seed_dump() -> String {
    compile(&common::booster_seed()).unwrap().dump(Flavour::Text)
}

#[track_caller]
fn has_line(dump: &str, line: &str) {
    assert!(
        dump.lines().any(|l| l == line),
        "the dump lacks the seed's line\n  {line}\n--- dump ---\n{dump}"
    );
}

/// The seed-numbered booster's dump has every one of `lines`.
#[track_caller]
fn has_lines(lines: &[&str]) {
    let dump = seed_dump();
    for line in lines {
        has_line(&dump, line);
    }
}

/// The seed-numbered booster's dump section that starts with the line `header` is `expected`.
#[track_caller]
fn section_is(header: &str, expected: &[&str]) {
    assert_eq!(section(&seed_dump(), header), expected);
}

/// The lines of the dump section that starts with the line `header`, up to the next blank line.
fn section<'a>(dump: &'a str, header: &str) -> Vec<&'a str> {
    dump.lines()
        .skip_while(|l| *l != header)
        .skip(1)
        .take_while(|l| !l.is_empty())
        .collect()
}

/// Eq. (7): `T_{j-1}`.
const EQ7: &[&str] = &[
    "T_{12-1} = U_1 U_{2,I2} U_4 U_{5,I1} U_6 U_{11,I1} U_12",
    "T_{8-1} = U_1 U_{2,I2} U_4 U_{5,I1} U_6 U_{11,I2} U_10 U_{9,I1} U_8",
    "T_{7-1} = U_1 U_{2,I2} U_4 U_{5,I2} U_7",
    "T_{19-1} = U_1 U_{2,I2} U_4 U_{5,I3} U_14 U_{18,I1} U_19",
    "T_{15-1} = U_1 U_{2,I2} U_4 U_{5,I3} U_14 U_{18,I2} U_17 U_{16,I1} U_15",
    "T_{9-1} = U_1 U_{2,I2} U_4 U_{5,I1} U_6 U_{11,I2} U_10 U_{9,I2}",
    "T_{3-1} = U_1 U_{2,I1} U_3",
    "T_{2-1} = U_1 U_{2,I3}",
    "T_{13-1} = U_1 U_{2,I2} U_4 U_{5,I3} U_14 U_{18,I2} U_17 U_{16,I2} U_13",
];

/// Eqs. (8a)–(8g): `G_{j-k}` (8a: first GE of body 2; 8b: second GE of body 2, whose
/// `G_{3-2}` is the same block; 8c: bodies 5; 8d: 9; 8e: 11; 8f: 16; 8g: 18).
const EQ8: &[&str] = &[
    // (8a)
    "G_{12-2} = H_{2,I2} U_4 U_{5,I1} U_6 U_{11,I1} U_12",
    "G_{8-2} = H_{2,I2} U_4 U_{5,I1} U_6 U_{11,I2} U_10 U_{9,I1} U_8",
    "G_{7-2} = H_{2,I2} U_4 U_{5,I2} U_7",
    "G_{19-2} = H_{2,I2} U_4 U_{5,I3} U_14 U_{18,I1} U_19",
    "G_{15-2} = H_{2,I2} U_4 U_{5,I3} U_14 U_{18,I2} U_17 U_{16,I1} U_15",
    "G_{9-2} = H_{2,I2} U_4 U_{5,I1} U_6 U_{11,I2} U_10 U_{9,I2}",
    "G_{3-2} = -H_{2,I1} U_3",
    "G_{13-2} = H_{2,I2} U_4 U_{5,I3} U_14 U_{18,I2} U_17 U_{16,I2} U_13",
    // (8b)
    "G_{2-2} = H_{2,I3}",
    // (8c)
    "G_{12-5} = -H_{5,I1} U_6 U_{11,I1} U_12",
    "G_{8-5} = -H_{5,I1} U_6 U_{11,I2} U_10 U_{9,I1} U_8",
    "G_{7-5} = H_{5,I2} U_7",
    "G_{19-5} = H_{5,I3} U_14 U_{18,I1} U_19",
    "G_{15-5} = H_{5,I3} U_14 U_{18,I2} U_17 U_{16,I1} U_15",
    "G_{9-5} = -H_{5,I1} U_6 U_{11,I2} U_10 U_{9,I2}",
    "G_{13-5} = H_{5,I3} U_14 U_{18,I2} U_17 U_{16,I2} U_13",
    // (8d)
    "G_{8-9} = -H_{9,I1} U_8",
    "G_{9-9} = H_{9,I2}",
    // (8e)
    "G_{12-11} = -H_{11,I1} U_12",
    "G_{8-11} = H_{11,I2} U_10 U_{9,I1} U_8",
    "G_{9-11} = H_{11,I2} U_10 U_{9,I2}",
    // (8f)
    "G_{15-16} = -H_{16,I1} U_15",
    "G_{13-16} = H_{16,I2} U_13",
    // (8g)
    "G_{19-18} = -H_{18,I1} U_19",
    "G_{15-18} = H_{18,I2} U_17 U_{16,I1} U_15",
    "G_{13-18} = H_{18,I2} U_17 U_{16,I2} U_13",
];

/// Eqs. (9a), (9b): `S_{j-k}`.
const EQ9: &[&str] = &[
    // (9a)
    "S_{12-11} = -E_{11,I1} U_12",
    "S_{8-11} = E_{11,I2} U_10 U_{9,I1} U_8",
    "S_{9-11} = E_{11,I2} U_10 U_{9,I2}",
    // (9b)
    "S_{19-18} = -E_{18,I1} U_19",
    "S_{15-18} = E_{18,I2} U_17 U_{16,I1} U_15",
    "S_{13-18} = E_{18,I2} U_17 U_{16,I2} U_13",
];

/// The sums of Eqs. (7)–(9), as the seed writes them (its "Or," forms).
const SUMS: &[&str] = &[
    // (7)
    "Z_{1,0} = T_{12-1} Z_{12,0} + T_{8-1} Z_{8,0} + T_{7-1} Z_{7,0} + T_{19-1} Z_{19,0} + T_{15-1} Z_{15,0} \
     + T_{9-1} Z_{9,0} + T_{3-1} Z_{9,3} + T_{2-1} Z_{2,0} + T_{13-1} Z_{2,13}",
    // (8a)
    "G_{12-2} Z_{12,0} + G_{8-2} Z_{8,0} + G_{7-2} Z_{7,0} + G_{19-2} Z_{19,0} + G_{15-2} Z_{15,0} \
     + G_{9-2} Z_{9,0} + G_{3-2} Z_{9,3} + G_{13-2} Z_{2,13} = 0",
    // (8b)
    "G_{3-2} Z_{9,3} + G_{2-2} Z_{2,0} = 0",
    // (8c), first GE of body 5
    "G_{12-5} Z_{12,0} + G_{8-5} Z_{8,0} + G_{7-5} Z_{7,0} + G_{9-5} Z_{9,0} = 0",
    // (8c), second GE of body 5 (the seed's stray comma after G_{15-5} Z_{15,0} is dropped)
    "G_{12-5} Z_{12,0} + G_{8-5} Z_{8,0} + G_{19-5} Z_{19,0} + G_{15-5} Z_{15,0} + G_{9-5} Z_{9,0} \
     + G_{13-5} Z_{2,13} = 0",
    // (8d)
    "G_{8-9} Z_{8,0} + G_{9-9} Z_{9,0} = 0",
    // (8e)
    "G_{12-11} Z_{12,0} + G_{8-11} Z_{8,0} + G_{9-11} Z_{9,0} = 0",
    // (8f)
    "G_{15-16} Z_{15,0} + G_{13-16} Z_{2,13} = 0",
    // (8g)
    "G_{19-18} Z_{19,0} + G_{15-18} Z_{15,0} + G_{13-18} Z_{2,13} = 0",
    // (9a)
    "S_{12-11} Z_{12,0} + S_{8-11} Z_{8,0} + S_{9-11} Z_{9,0} = 0",
    // (9b). Slip: the seed prints `S_{13-18} Z_{2,3}`; the boundary at the cut of spring 13 is
    // Z_{2,13} (Eqs. 7, 8a, 8c, 8f, 8g, 11a); Z_{2,3} is the interior state between spring 3 and
    // body 2, eliminated in Eq. (7).
    "S_{19-18} Z_{19,0} + S_{15-18} Z_{15,0} + S_{13-18} Z_{2,13} = 0",
];

#[test]
fn sizes_of_eqs_10_and_12() {
    let dump = seed_dump();
    // Eq. (10): 16×32; Eq. (12): 16×28; after the boundary conditions 16×16 (Sect. 2.4).
    assert_eq!(dump.lines().next(), Some("U_all: 16x32 -> 16x28 -> 16x16"));
}

#[test]
fn transfer_blocks_of_eq_7() {
    has_lines(EQ7);
}

#[test]
fn geometric_blocks_of_eqs_8a_to_8g() {
    has_lines(EQ8);
}

#[test]
fn supplementary_blocks_of_eqs_9a_9b() {
    has_lines(EQ9);
}

#[test]
fn sums_of_eqs_7_to_9() {
    has_lines(SUMS);
}

#[test]
fn every_block_of_the_dump_is_the_seeds() {
    let dump = seed_dump();
    let seed: Vec<&str> = EQ7.iter().chain(EQ8).chain(EQ9).copied().collect();
    let mut defined = 0;
    for l in dump.lines() {
        let is_definition = ["T_{", "G_{", "S_{"].iter().any(|p| l.starts_with(p)) && !l.contains(" Z_");
        if is_definition {
            defined += 1;
            assert!(
                seed.contains(&l),
                "the dump defines a block the seed does not have: {l}"
            );
        }
    }
    // 9 T blocks (Eq. 7); G blocks per GE: body 2: 8 (8a) + 2 (8b, G_{3-2} again), body 5:
    // 4 + 6 (8c, G_{12-5}, G_{8-5}, G_{9-5} in both), 9: 2, 11: 3, 16: 2, 18: 3; 3 + 3 S blocks.
    assert_eq!(defined, 9 + (8 + 2) + (4 + 6) + 2 + 3 + 2 + 3 + (3 + 3));
}

#[test]
fn cut_relations_of_eq_11() {
    let dump = seed_dump();
    // (11a), (11b)
    assert_eq!(
        section(&dump, "# cut relations, Eq. (11)"),
        ["Z_{9,0} = C Z_{9,3}", "Z_{2,0} = C Z_{2,13}", "C = diag(1, -1)"]
    );
}

#[test]
fn block_layout_of_eq_10() {
    let expected = [
        // Z_all of Eq. (10). Slip: the seed prints Z_{2,3} for the ninth column, Z_{2,13}.
        "columns: Z_{12,0} | Z_{8,0} | Z_{7,0} | Z_{19,0} | Z_{15,0} | Z_{9,0} | Z_{9,3} | Z_{2,0} | Z_{2,13} | Z_{1,0}",
        "[ T_{12-1} | T_{8-1} | T_{7-1} | T_{19-1} | T_{15-1} | T_{9-1} | T_{3-1} | T_{2-1} | T_{13-1} | -I ]",
        // Slip: the seed prints G_{18-2} and G_{17-2} in the columns of Z_{8,0} and Z_{7,0};
        // Eq. (8a) defines G_{8-2} and G_{7-2} there, and 17, 18 are not tips.
        "[ G_{12-2} | G_{8-2} | G_{7-2} | G_{19-2} | G_{15-2} | G_{9-2} | G_{3-2} | 0 | G_{13-2} | 0 ]",
        "[ 0 | 0 | 0 | 0 | 0 | 0 | G_{3-2} | G_{2-2} | 0 | 0 ]",
        "[ G_{12-5} | G_{8-5} | G_{7-5} | 0 | 0 | G_{9-5} | 0 | 0 | 0 | 0 ]",
        "[ G_{12-5} | G_{8-5} | 0 | G_{19-5} | G_{15-5} | G_{9-5} | 0 | 0 | G_{13-5} | 0 ]",
        // Slip: the seed prints G_{18-9}; Eq. (8d) defines G_{8-9} (column Z_{8,0}).
        "[ 0 | G_{8-9} | 0 | 0 | 0 | G_{9-9} | 0 | 0 | 0 | 0 ]",
        "[ G_{12-11} | G_{8-11} | 0 | 0 | 0 | G_{9-11} | 0 | 0 | 0 | 0 ]",
        "[ 0 | 0 | 0 | 0 | G_{15-16} | 0 | 0 | 0 | G_{13-16} | 0 ]",
        "[ 0 | 0 | 0 | G_{19-18} | G_{15-18} | 0 | 0 | 0 | G_{13-18} | 0 ]",
        "[ S_{12-11} | S_{8-11} | 0 | 0 | 0 | S_{9-11} | 0 | 0 | 0 | 0 ]",
        "[ 0 | 0 | 0 | S_{19-18} | S_{15-18} | 0 | 0 | 0 | S_{13-18} | 0 ]",
    ];
    section_is("# block layout of U_all before the cut relations, Eq. (10)", &expected);
}

#[test]
fn block_layout_of_eq_12() {
    // Slips of the seed's Eq. (12), followed here by the mechanics: the cut matrix C of Eq. (11)
    // is printed as G (`T_{9-1}G + T_{3-1}`, `T_{2-1}G + T_{13-1}`, `G_{9-2}G + G_{3-2}`,
    // `G_{2-2}G`, `G_{9-9}G`, `G_{9-11}G`, `S_{9-11}G`), row 4 prints `G_{9-5G}` for `G_{9-5} C`,
    // row 5 leaves the Z_{15,0} entry empty where Eq. (8c) and row 5 of Eq. (10) have G_{15-5},
    // rows 2 and 6 repeat the G_{18-2}, G_{17-2}, G_{18-9} of Eq. (10), and Z_all prints Z_{2,3}
    // for Z_{2,13}.
    let expected = [
        "columns: Z_{12,0} | Z_{8,0} | Z_{7,0} | Z_{19,0} | Z_{15,0} | Z_{9,3} | Z_{2,13} | Z_{1,0}",
        "[ T_{12-1} | T_{8-1} | T_{7-1} | T_{19-1} | T_{15-1} | T_{9-1} C + T_{3-1} | T_{2-1} C + T_{13-1} | -I ]",
        "[ G_{12-2} | G_{8-2} | G_{7-2} | G_{19-2} | G_{15-2} | G_{9-2} C + G_{3-2} | G_{13-2} | 0 ]",
        "[ 0 | 0 | 0 | 0 | 0 | G_{3-2} | G_{2-2} C | 0 ]",
        "[ G_{12-5} | G_{8-5} | G_{7-5} | 0 | 0 | G_{9-5} C | 0 | 0 ]",
        "[ G_{12-5} | G_{8-5} | 0 | G_{19-5} | G_{15-5} | G_{9-5} C | G_{13-5} | 0 ]",
        "[ 0 | G_{8-9} | 0 | 0 | 0 | G_{9-9} C | 0 | 0 ]",
        "[ G_{12-11} | G_{8-11} | 0 | 0 | 0 | G_{9-11} C | 0 | 0 ]",
        "[ 0 | 0 | 0 | 0 | G_{15-16} | 0 | G_{13-16} | 0 ]",
        "[ 0 | 0 | 0 | G_{19-18} | G_{15-18} | 0 | G_{13-18} | 0 ]",
        "[ S_{12-11} | S_{8-11} | 0 | 0 | 0 | S_{9-11} C | 0 | 0 ]",
        "[ 0 | 0 | 0 | S_{19-18} | S_{15-18} | 0 | S_{13-18} | 0 ]",
    ];
    section_is("# block layout of U_all after the cut relations, Eq. (12)", &expected);
}

#[test]
fn row_heights_match_the_seed_count() {
    // 16 rows: 4 transfer rows (Z_{1,0} is a beam state), one Y row for each of the GEs of
    // bodies 2 (two), 5 (two), 9 and 16, two (Y, Θ) for 11 and 18, one moment balance each for
    // 11 and 18 (Sect. 2.4, "Up to now, the equilibrium condition of the moments ... is missing").
    let c = compile(&common::booster_seed()).unwrap();
    let heights: Vec<usize> = c.parts[0].equations.rows.iter().map(|r| r.entries.len()).collect();
    assert_eq!(heights, [4, 1, 1, 1, 1, 1, 2, 1, 2, 1, 1]);
}
