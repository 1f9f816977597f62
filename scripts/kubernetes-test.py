"""The Kubernetes Indexed Job of docs/farm.md, checked two ways (run by scripts/kubernetes-test.sh):

1. validated against the batch/v1 Job schema (kubernetes-validate, strict: an unknown field
   fails), and a copy with a misspelt field must fail, so that the validator is real;
2. its container run locally: the same args and environment, each of its `completions`
   indexes as JOB_COMPLETION_INDEX, with the shared volume mapped to a scratch folder and the
   model, frame range and size scaled down; the union of the tasks' images must equal one
   unsharded run byte for byte.
"""

import filecmp
import os
import pathlib
import re
import subprocess
import sys
import tempfile

import yaml

repo = pathlib.Path(__file__).resolve().parent.parent
lightshow = sys.argv[1]

text = (repo / "docs/farm.md").read_text()
match = re.search(r"## Kubernetes Indexed Job.*?```yaml\n(.*?)```", text, re.S)
if not match:
    sys.exit("kubernetes-test: no yaml block under 'Kubernetes Indexed Job' in docs/farm.md")
manifest = match.group(1)

with tempfile.TemporaryDirectory() as scratch:
    scratch = pathlib.Path(scratch)
    job_file = scratch / "job.yaml"
    job_file.write_text(manifest)
    subprocess.run(["kubernetes-validate", "--strict", "--quiet", str(job_file)], check=True)
    broken = scratch / "broken.yaml"
    broken.write_text(manifest.replace("completionMode", "completionMod"))
    if subprocess.run(["kubernetes-validate", "--strict", "--quiet", str(broken)],
                      capture_output=True).returncode == 0:
        sys.exit("kubernetes-test: the validator accepted a misspelt field")
    print("kubernetes-test: the Job validates against batch/v1 (strict)", file=sys.stderr)

    job = yaml.safe_load(manifest)
    spec = job["spec"]
    assert spec["completionMode"] == "Indexed", spec
    container = spec["template"]["spec"]["containers"][0]
    env = {e["name"]: e["value"] for e in container.get("env", [])}
    shared = container["volumeMounts"][0]["mountPath"]
    model = repo / "tests/data/gltf/RiggedSimple/glTF-Binary/RiggedSimple.glb"
    scaled = {"--frames": "0..9", "--width": "96", "--height": "64"}

    def local_args(out_root):
        args = []
        values = iter(container["args"])
        for arg in values:
            if arg in scaled:
                args += [arg, scaled[arg]]
                next(values)
            elif arg.endswith(".glb") or arg.endswith(".gltf"):
                args.append(str(model))
            else:
                args.append(arg.replace(shared, str(out_root)))
        return args

    tasks = scratch / "tasks"
    for index in range(spec["completions"]):
        task_env = dict(os.environ, **env, JOB_COMPLETION_INDEX=str(index))
        subprocess.run([lightshow] + local_args(tasks), env=task_env, check=True,
                       stdout=subprocess.DEVNULL)
    whole = scratch / "whole"
    plain = dict(os.environ)
    for k in ("JOB_COMPLETION_INDEX", "LIGHTSHOW_SHARD_COUNT"):
        plain.pop(k, None)
    subprocess.run([lightshow] + local_args(whole), env=plain, check=True, stdout=subprocess.DEVNULL)
    a, b = sorted(os.listdir(tasks / "out")), sorted(os.listdir(whole / "out"))
    if a != b:
        sys.exit(f"kubernetes-test: the tasks wrote {a}, one run {b}")
    differing = [f for f in a if not filecmp.cmp(tasks / "out" / f, whole / "out" / f, shallow=False)]
    if differing:
        sys.exit(f"kubernetes-test: {differing} differ from one run")
    print(f"kubernetes-test: {spec['completions']} indexed tasks ran the container's command; "
          f"their {len(a)} images equal one run", file=sys.stderr)
