# A shipped policy (docs/assets.md): how it was trained, its checkpoint and what it flew.
{kind: demo, world: columns, policy: teacher_pa, recipe: null, trained_by: pafl-train experiment=columns_case0_teacher (make
    train), commit: 3fbb468, was: assets/columns_teacher, checkpoint: model_500.pt, sha256: e1871a4f6c8e767deda773de2f121c2e0f868f8aca2c9ed8c27ee5f7358f314e,
  evaluation: null}
