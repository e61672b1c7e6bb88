# A shipped policy (docs/assets.md): how it was trained, its checkpoint and what it flew.
{kind: demo, world: columns, policy: student_pa, recipe: null, trained_by: 'pafl-vision experiment=columns_student_all (its
    teacher, assets/columns_teacher_all, lives in git history: docs/assets.md)', commit: 3f1623c, was: assets/columns_student_all,
  checkpoint: model_9.pt, sha256: f843adeea18688d98c6f57fc5024724b498ce4444c976e826427af28e5df5e4c, evaluation: null}
