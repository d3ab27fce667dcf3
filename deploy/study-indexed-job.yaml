# A design study's shards as a Kubernetes Indexed Job: pod K of N (JOB_COMPLETION_INDEX,
# 0 to N-1) runs `mileage study NAME --shard K/N` and writes its part to a shared volume;
# a second Job, applied once the first is complete, merges the parts into the study's
# table (the same, bit for bit, as one machine's run).
#
#   kubectl apply -f deploy/study-indexed-job.yaml -l mileage-study/step=run
#   kubectl wait --for=condition=complete job/mileage-study-shards --timeout=6h
#   kubectl apply -f deploy/study-indexed-job.yaml -l mileage-study/step=merge
#   kubectl wait --for=condition=complete job/mileage-study-merge --timeout=1h
#   kubectl logs job/mileage-study-merge        # the table; also table.csv on the volume
#
# To change the number of shards, change completions, parallelism and SHARD_COUNT
# together. The image is one with the mileage binary on its PATH (`cargo build --release`
# puts it at target/release/mileage); every pod and the merge must run the same build.
# The volume must be writable from several nodes at once (ReadWriteMany). Delete both Jobs
# (and the volume) before running another study under the same names.
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: mileage-study-shards
  labels:
    mileage-study/step: run
spec:
  accessModes: [ReadWriteMany]
  resources:
    requests:
      storage: 1Gi
---
apiVersion: batch/v1
kind: Job
metadata:
  name: mileage-study-shards
  labels:
    mileage-study/step: run
spec:
  completionMode: Indexed
  completions: 4
  parallelism: 4
  backoffLimit: 8
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: shard
          image: mileage-studio:latest
          env:
            - name: SHARD_COUNT
              value: "4"
            - name: STUDY
              value: sections
            - name: STUDY_ARGS
              value: "--seeds 3"
          command: ["/bin/sh", "-c"]
          args:
            - >-
              exec mileage study "$STUDY" $STUDY_ARGS --threads 2
              --shard "$JOB_COMPLETION_INDEX/$SHARD_COUNT"
              --out "/shards/part-$JOB_COMPLETION_INDEX.json"
          resources:
            requests:
              cpu: "2"
          volumeMounts:
            - name: shards
              mountPath: /shards
      volumes:
        - name: shards
          persistentVolumeClaim:
            claimName: mileage-study-shards
---
apiVersion: batch/v1
kind: Job
metadata:
  name: mileage-study-merge
  labels:
    mileage-study/step: merge
spec:
  backoffLimit: 0
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: merge
          image: mileage-studio:latest
          command: ["/bin/sh", "-c"]
          args:
            - exec mileage study merge /shards/part-*.json --csv /shards/table.csv
          volumeMounts:
            - name: shards
              mountPath: /shards
      volumes:
        - name: shards
          persistentVolumeClaim:
            claimName: mileage-study-shards
