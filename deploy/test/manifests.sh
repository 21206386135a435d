#!/usr/bin/env bash
# The Kubernetes manifests (deploy/k8s, deploy/cloud) validated against the Kubernetes API
# schemas, strictly (an unknown field fails), with PyPI's kubernetes-validate, which ships
# them. A copy with a misspelt field must fail, so the check is known to bite.
#
#   deploy/test/manifests.sh     (from anywhere; installs kubernetes-validate in a virtual
#                                 environment, $RZERO_VENV or a temporary one)
set -euo pipefail
cd "$(dirname "$0")/../.."
version=${KUBERNETES_VERSION:-1.37.0}
venv=${RZERO_VENV:-}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
if [ -z "$venv" ]; then
  venv=$tmp/venv
fi
if [ ! -x "$venv/bin/kubernetes-validate" ]; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install -q kubernetes-validate==1.37.0
fi
validate() { "$venv/bin/kubernetes-validate" --strict --quiet -k "$version" "$@"; }
# kustomization.yaml is kustomize's, not the API's (selfplay/tests/deploy.rs checks it lists
# every manifest).
manifests=()
for file in deploy/k8s/*.yaml deploy/cloud/*.yaml; do
  [ "$(basename "$file")" = kustomization.yaml ] || manifests+=("$file")
done
validate "${manifests[@]}"
sed 's/periodSeconds:/periodSecond:/' deploy/k8s/learner.yaml >"$tmp/misspelt.yaml"
if validate "$tmp/misspelt.yaml" >/dev/null 2>&1; then
  echo "manifests: a misspelt field passed validation" >&2
  exit 1
fi
count=$(cat "${manifests[@]}" | grep -c '^kind:')
echo "manifests: $count resources in ${#manifests[@]} files valid against Kubernetes $version"
