# A friction-sensitivity sweep as a Kubernetes Indexed Job: pod K of N runs shard K/N
# (--shards N: trigrasp reads K from JOB_COMPLETION_INDEX, which Kubernetes sets, and N
# from the flag; without --shards the variable is ignored) into /data/shards/K on a
# shared volume; the merge Job waits until all N shards are complete and writes
# /data/merged: the results one unsharded sweep writes, byte for byte.
#
#   kubectl apply -f examples/cluster/sweep-indexed-job.yaml
#   kubectl wait --for=condition=complete job/trigrasp-merge --timeout=24h
#
# The image must contain the trigrasp binary and the scenario (see the README,
# "Running on a cluster"). Keep completions, parallelism, --shards and SHARDS equal.
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: trigrasp-data
spec:
  accessModes: ["ReadWriteMany"]
  resources:
    requests:
      storage: 20Gi
---
apiVersion: batch/v1
kind: Job
metadata:
  name: trigrasp-sweep
spec:
  completionMode: Indexed
  completions: 8
  parallelism: 8
  backoffLimitPerIndex: 3
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: shard
          image: trigrasp:0.1.0
          resources:
            requests:
              cpu: "2"
          # A retried pod continues its shard's journal: --resume whenever the directory
          # holds a run (a finished one with the same settings is kept, exit 0; one with
          # other settings is refused, exit 2).
          command: ["sh", "-c"]
          args:
            - |
              set -eu
              dir=/data/shards/$JOB_COMPLETION_INDEX
              resume=""
              if [ -f "$dir/.trigrasp-run/manifest.json" ]; then
                resume=--resume
              fi
              mkdir -p /data/shards
              exec trigrasp sweep /scenarios/paper-trapezoid.toml --half-angles 1:45:1 \
                --grasps 10000000 --seed 1 --shards 8 --output "$dir" $resume
          volumeMounts:
            - name: data
              mountPath: /data
      volumes:
        - name: data
          persistentVolumeClaim:
            claimName: trigrasp-data
---
apiVersion: batch/v1
kind: Job
metadata:
  name: trigrasp-merge
spec:
  backoffLimit: 2
  template:
    spec:
      restartPolicy: Never
      initContainers:
        # Waits until every shard's journal says complete.
        - name: wait-for-shards
          image: trigrasp:0.1.0
          env:
            - name: SHARDS
              value: "8"
          command: ["sh", "-c"]
          args:
            - |
              until [ "$(grep -l '"complete": true' /data/shards/*/.trigrasp-run/manifest.json 2>/dev/null | wc -l)" -ge "$SHARDS" ]; do
                sleep 30
              done
          volumeMounts:
            - name: data
              mountPath: /data
      containers:
        - name: merge
          image: trigrasp:0.1.0
          command: ["sh", "-c"]
          args:
            - exec trigrasp merge /data/shards/* --output /data/merged
          volumeMounts:
            - name: data
              mountPath: /data
      volumes:
        - name: data
          persistentVolumeClaim:
            claimName: trigrasp-data
