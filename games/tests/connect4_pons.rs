//! The compiled-in copies of Pons' sets are the files in `data/connect4/`, line for line, and a
//! malformed set is refused with the file and line.

use crate::connect4_support::data_path;
use rzero_games::connect4::pons::{SETS, parse};

#[test]
fn compiled_in_sets_equal_the_data_files() {
    for set in &SETS {
        let built_in = set.positions().expect("the compiled-in set parses");
        let on_disk = set
            .read_from(&data_path("connect4"))
            .expect("the file parses");
        assert_eq!(built_in.len(), 1000, "{}", set.file);
        for (a, b) in built_in.iter().zip(&on_disk) {
            assert_eq!((&a.moves, a.score), (&b.moves, b.score), "{}", set.file);
            assert_eq!(a.game.key(), b.game.key());
        }
    }
}

#[test]
fn malformed_lines_are_refused_with_their_place() {
    let err = parse("t", "4455 18\n44x5 3\n").unwrap_err();
    assert!(err.0.starts_with("t:2:"), "{err}");
    assert!(parse("t", "4455\n").unwrap_err().0.contains("expected"));
    assert!(
        parse("t", "4455 many\n")
            .unwrap_err()
            .0
            .contains("not a score")
    );
    assert!(
        SETS[0]
            .read_from(std::path::Path::new("no/such/dir"))
            .is_err()
    );
}
