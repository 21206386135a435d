//! The ratings as a plain-text table, strongest first.

use crate::statistics::elo::Ratings;

const HEADER: [&str; 8] = [
    "Rank", "Player", "Elo", "+-95%", "Games", "Score", "W/D/L", "LOS",
];

/// Renders rank, player, Elo, 95% interval, games, score, W/D/L and the likelihood of
/// superiority over the next player down; then notes on the anchor and the prior.
pub fn render(ratings: &Ratings) -> String {
    let order = ratings.ranking();
    let mut rows = vec![HEADER.iter().map(|s| s.to_string()).collect::<Vec<_>>()];
    for (rank, &i) in order.iter().enumerate() {
        let p = &ratings.players()[i];
        let los = order
            .get(rank + 1)
            .map_or("-".into(), |&j| percent(ratings.los(i, j)));
        rows.push(vec![
            (rank + 1).to_string(),
            p.name.clone(),
            format!("{:+.1}", p.elo),
            format!("{:.1}", p.ci95),
            p.games().to_string(),
            percent(p.score()),
            format!("{}/{}/{}", p.wins, p.draws, p.losses),
            los,
        ]);
    }
    let mut out = layout(&rows);
    let anchor = &ratings.players()[ratings.anchor()].name;
    out.push_str(&format!(
        "Elo relative to {anchor} (fixed at 0); LOS: P(stronger than next).\n"
    ));
    if ratings.prior_applied() {
        out.push_str(
            "Some records were all wins or all losses: virtual draws vs the anchor added.\n",
        );
    }
    out
}

fn percent(p: f64) -> String {
    format!("{:.1}%", 100.0 * p)
}

/// Pads the columns to equal width: the player name left-aligned, numbers right-aligned.
fn layout(rows: &[Vec<String>]) -> String {
    let columns = rows[0].len();
    let width: Vec<usize> = (0..columns)
        .map(|c| rows.iter().map(|r| r[c].chars().count()).max().unwrap_or(0))
        .collect();
    let mut out = String::new();
    for row in rows {
        let cells: Vec<String> = row
            .iter()
            .enumerate()
            .map(|(c, cell)| match c {
                1 => format!("{cell:<w$}", w = width[c]),
                _ => format!("{cell:>w$}", w = width[c]),
            })
            .collect();
        out.push_str(cells.join("  ").trim_end());
        out.push('\n');
    }
    out
}
