//! The deployment in `deploy/`: the Kubernetes manifests parse, run the image that the README
//! page builds with the Dockerfile, and pass the roles arguments `selfplay` accepts.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::Command;

use yaml_rust2::{Yaml, YamlLoader};

fn deploy() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../deploy")
}

/// Every document of every manifest in `deploy/k8s`, with its file's name.
fn documents() -> Vec<(String, Yaml)> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(deploy().join("k8s"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    files.sort();
    files.iter().flat_map(|path| documents_of(path)).collect()
}

/// The documents of the manifest `path`, each with the file's name.
fn documents_of(path: &Path) -> Vec<(String, Yaml)> {
    let name = path.file_name().unwrap().to_string_lossy().into_owned();
    assert!(name.ends_with(".yaml"), "{name}: manifests are .yaml");
    let text = std::fs::read_to_string(path).unwrap();
    let parsed = YamlLoader::load_from_str(&text).unwrap_or_else(|e| panic!("{name}: {e}"));
    parsed
        .into_iter()
        .map(|doc| {
            assert!(
                doc["kind"].as_str().is_some(),
                "{name}: a document without a kind"
            );
            (name.clone(), doc)
        })
        .collect()
}

/// The string pairs of a mapping (a ConfigMap's `data`, a Secret's `stringData`).
fn pairs(map: &Yaml) -> HashMap<String, String> {
    map.as_hash()
        .into_iter()
        .flatten()
        .map(|(k, v)| {
            (
                k.as_str().unwrap().to_owned(),
                v.as_str().unwrap().to_owned(),
            )
        })
        .collect()
}

fn named<'a>(docs: &'a [(String, Yaml)], kind: &str, name: &str) -> &'a Yaml {
    docs.iter()
        .map(|(_, d)| d)
        .find(|d| d["kind"].as_str() == Some(kind) && d["metadata"]["name"].as_str() == Some(name))
        .unwrap_or_else(|| panic!("no {kind} {name}"))
}

/// The image tag that `deploy/README.md` builds (`docker build ... -t IMAGE .`).
fn image_built() -> String {
    let readme = std::fs::read_to_string(deploy().join("README.md")).unwrap();
    let line = readme
        .lines()
        .find(|l| l.trim_start().starts_with("docker build"))
        .expect("README.md builds the image");
    let words: Vec<&str> = line.split_whitespace().collect();
    let at = words
        .iter()
        .position(|w| *w == "-t")
        .expect("docker build -t IMAGE");
    let dockerfile = words[words.iter().position(|w| *w == "-f").unwrap() + 1];
    assert_eq!(dockerfile, "deploy/Dockerfile");
    words[at + 1].to_owned()
}

/// `$(VAR)` in `arg` replaced from `vars`, as Kubernetes expands container arguments.
fn expand(arg: &str, vars: &HashMap<String, String>) -> String {
    let mut out = arg.to_owned();
    for (k, v) in vars {
        out = out.replace(&format!("$({k})"), v);
    }
    assert!(!out.contains("$("), "{arg}: a variable the ConfigMap lacks");
    out
}

#[test]
fn the_manifests_run_the_built_image_with_arguments_selfplay_accepts() {
    let docs = documents();
    let image = image_built();
    let config = named(&docs, "ConfigMap", "rzero-run");
    let vars = pairs(&config["data"]);
    let secret = named(&docs, "Secret", "rzero-store");
    for key in ["AWS_ACCESS_KEY_ID", "AWS_SECRET_ACCESS_KEY"] {
        assert!(
            secret["stringData"][key].as_str().is_some(),
            "the Secret lacks {key}"
        );
    }
    let learner = named(&docs, "Deployment", "rzero-learner");
    assert_eq!(learner["spec"]["replicas"].as_i64(), Some(1), "one learner");
    assert_eq!(
        learner["spec"]["strategy"]["type"].as_str(),
        Some("Recreate")
    );
    let actors = named(&docs, "Deployment", "rzero-actors");
    assert!(actors["spec"]["replicas"].as_i64().is_some_and(|n| n >= 1));
    for (deployment, role) in [(learner, "learner"), (actors, "actor")] {
        let containers = deployment["spec"]["template"]["spec"]["containers"]
            .as_vec()
            .unwrap();
        assert_eq!(containers.len(), 1);
        let c = &containers[0];
        assert_eq!(c["image"].as_str(), Some(image.as_str()), "{role}");
        let sources: Vec<&str> = c["envFrom"]
            .as_vec()
            .unwrap()
            .iter()
            .filter_map(|s| {
                s["configMapRef"]["name"]
                    .as_str()
                    .or(s["secretRef"]["name"].as_str())
            })
            .collect();
        assert_eq!(sources, ["rzero-run", "rzero-store"], "{role}");
        let args: Vec<String> = c["args"]
            .as_vec()
            .unwrap()
            .iter()
            .map(|a| expand(a.as_str().unwrap(), &vars))
            .collect();
        assert_eq!(args[0], role);
        assert_runs_well(deployment, c, role);
        // The image's entry point is `selfplay`; `--help` after the arguments parses them all
        // (an unknown flag or bad value fails first) and starts nothing.
        let out = Command::new(env!("CARGO_BIN_EXE_selfplay"))
            .args(&args)
            .arg("--help")
            .output()
            .unwrap();
        let text = String::from_utf8_lossy(&out.stdout);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success(), "{role} {args:?}: {stderr}");
        assert!(text.contains(&format!("Usage: selfplay {role}")), "{text}");
    }
    let listed = std::fs::read_to_string(deploy().join("k8s/kustomization.yaml")).unwrap();
    for (file, _) in &docs {
        if file != "kustomization.yaml" {
            assert!(
                listed.contains(&format!("- {file}")),
                "kustomization lacks {file}"
            );
        }
    }
}

/// A role's pod asks for resources, runs as the image's unprivileged user, is stopped by SIGTERM
/// within a bounded grace, and has a liveness probe reading the heartbeat file the role is
/// told to touch.
fn assert_runs_well(deployment: &Yaml, c: &Yaml, role: &str) {
    let pod = &deployment["spec"]["template"]["spec"];
    let requests = &c["resources"]["requests"];
    for resource in ["cpu", "memory"] {
        assert!(requests[resource].as_str().is_some(), "{role}: {resource}");
    }
    assert!(
        c["resources"]["limits"]["memory"].as_str().is_some(),
        "{role}"
    );
    assert_eq!(pod["securityContext"]["runAsNonRoot"].as_bool(), Some(true));
    assert_eq!(pod["securityContext"]["runAsUser"].as_i64(), Some(10001));
    let grace = pod["terminationGracePeriodSeconds"].as_i64();
    assert!(grace.is_some_and(|g| (1..=60).contains(&g)), "{role}");
    let heartbeat = c["env"]
        .as_vec()
        .unwrap()
        .iter()
        .find(|e| e["name"].as_str() == Some(rzero_selfplay::scaleout::HEARTBEAT))
        .and_then(|e| e["value"].as_str())
        .unwrap_or_else(|| panic!("{role}: no heartbeat file"));
    let probe = &c["livenessProbe"];
    let command: Vec<&str> = probe["exec"]["command"]
        .as_vec()
        .unwrap()
        .iter()
        .map(|w| w.as_str().unwrap())
        .collect();
    assert!(
        command.last().unwrap().contains(heartbeat),
        "{role}: {command:?}"
    );
    assert!(probe["periodSeconds"].as_i64().is_some(), "{role}");
    let mounted = c["volumeMounts"].as_vec().unwrap().iter().any(|m| {
        m["mountPath"]
            .as_str()
            .is_some_and(|p| heartbeat.starts_with(&format!("{p}/")))
    });
    assert!(mounted, "{role}: {heartbeat} is not on a mounted volume");
}

#[test]
fn the_dockerfile_ships_the_workspace_binaries() {
    let dockerfile = std::fs::read_to_string(deploy().join("Dockerfile")).unwrap();
    let arena = std::fs::read_to_string(deploy().join("../arena/Cargo.toml")).unwrap();
    let arena: toml::Table = arena.parse().unwrap();
    let mut bins = vec!["selfplay"];
    bins.extend(
        arena["bin"]
            .as_array()
            .unwrap()
            .iter()
            .map(|b| b["name"].as_str().unwrap()),
    );
    assert_eq!(bins, ["selfplay", "arena", "play"]);
    for bin in bins {
        assert!(
            dockerfile.contains(&format!("/target/release/{bin} ")),
            "{bin}"
        );
    }
    // tini is PID 1, so SIGTERM reaches selfplay (PID 1 itself would ignore it).
    let entrypoint = "ENTRYPOINT [\"tini\", \"--\", \"selfplay\"]";
    assert!(dockerfile.contains(entrypoint));
    // The image without Docker Hub: the same, from a host build.
    let prebuilt = std::fs::read_to_string(deploy().join("Dockerfile.prebuilt")).unwrap();
    assert!(prebuilt.contains("COPY selfplay arena play /usr/local/bin/"));
    assert!(prebuilt.contains(entrypoint));
    for file in [&dockerfile, &prebuilt] {
        assert!(file.contains("USER 10001"), "a non-root user");
    }
}

/// Whether `object_store`'s builder for the run URL's scheme reads the variable `name` (as
/// the run store passes it: the scheme's prefix, lowercased).
fn store_reads(scheme: &str, name: &str) -> bool {
    use object_store::{aws, azure, gcp};
    let key = name.to_ascii_lowercase();
    match scheme {
        "s3" => name.starts_with("AWS_") && key.parse::<aws::AmazonS3ConfigKey>().is_ok(),
        "gs" => name.starts_with("GOOGLE_") && key.parse::<gcp::GoogleConfigKey>().is_ok(),
        "az" => name.starts_with("AZURE_") && key.parse::<azure::AzureConfigKey>().is_ok(),
        _ => panic!("{scheme}: no such store"),
    }
}

#[test]
fn every_store_variant_sets_the_run_and_variables_its_store_reads() {
    let k8s = documents();
    let variants = [
        ("k8s/config.yaml", "s3"),
        ("cloud/s3.yaml", "s3"),
        ("cloud/gcs.yaml", "gs"),
        ("cloud/azure.yaml", "az"),
    ];
    let cloud: Vec<String> = std::fs::read_dir(deploy().join("cloud"))
        .unwrap()
        .map(|e| format!("cloud/{}", e.unwrap().file_name().to_string_lossy()))
        .collect();
    for file in &cloud {
        assert!(
            variants.iter().any(|(f, _)| f == file),
            "{file} is not checked"
        );
    }
    for (file, scheme) in variants {
        let docs = documents_of(&deploy().join(file));
        assert_eq!(docs.len(), 2, "{file}: a ConfigMap and a Secret");
        let config = pairs(&named(&docs, "ConfigMap", "rzero-run")["data"]);
        let secret = pairs(&named(&docs, "Secret", "rzero-store")["stringData"]);
        let run = &config["RZERO_RUN"];
        assert!(run.starts_with(&format!("{scheme}://")), "{file}: {run}");
        assert!(
            config["RZERO_GAME"]
                .parse::<rzero_selfplay::GameKind>()
                .is_ok()
        );
        for name in config.keys().chain(secret.keys()) {
            assert!(
                name.starts_with("RZERO_") || store_reads(scheme, name),
                "{file}: {name} is read by no {scheme}:// store"
            );
        }
        // The roles' arguments name only variables the variant defines.
        for deployment in ["rzero-learner", "rzero-actors"] {
            let c =
                &named(&k8s, "Deployment", deployment)["spec"]["template"]["spec"]["containers"][0];
            for arg in c["args"].as_vec().unwrap() {
                expand(arg.as_str().unwrap(), &config);
            }
        }
    }
}

/// Waits up to 30 s for `file` to appear while `child` runs, then stops the child.
fn touched_while_running(mut child: std::process::Child, file: &Path) -> bool {
    let started = std::time::Instant::now();
    let mut touched = false;
    while !touched && started.elapsed() < std::time::Duration::from_secs(30) {
        if child.try_wait().unwrap().is_some() {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(100));
        touched = file.exists();
    }
    let _ = child.kill();
    let _ = child.wait();
    touched
}

#[test]
fn both_roles_touch_the_heartbeat_file_the_liveness_probes_read() {
    let scratch = tempfile::tempdir().unwrap();
    let run = scratch.path().join("run");
    let run = run.to_str().unwrap();
    // An actor waiting for a run no learner has created yet still shows it is alive.
    let actor_beat = scratch.path().join("actor-heartbeat");
    let actor = Command::new(env!("CARGO_BIN_EXE_selfplay"))
        .args(["actor", "--run", run, "--threads", "1"])
        .env(rzero_selfplay::scaleout::HEARTBEAT, &actor_beat)
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    assert!(touched_while_running(actor, &actor_beat), "the actor's");
    // A learner, once it holds the lease (renewed every half second here).
    let learner_beat = scratch.path().join("learner-heartbeat");
    let work = scratch.path().join("work");
    let learner = Command::new(env!("CARGO_BIN_EXE_selfplay"))
        .args([
            "learner",
            "--run",
            run,
            "--game",
            "tictactoe",
            "--lease-seconds",
            "2",
        ])
        .arg("--work")
        .arg(&work)
        .env(rzero_selfplay::scaleout::HEARTBEAT, &learner_beat)
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    assert!(
        touched_while_running(learner, &learner_beat),
        "the learner's"
    );
}
